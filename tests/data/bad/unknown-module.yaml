# expect: did you mean `lidar`
name: x
window: { steps: 1 }
modules:
  - { name: lidar, rate_hz: 10 }
  - { name: fusion, rate_hz: 10 }
tests:
  - { name: fusion-lidar, tester: fusion, tested: lidr }
