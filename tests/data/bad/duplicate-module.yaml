# expect: a second module is named `lidar`
name: x
window: { steps: 1 }
modules:
  - { name: lidar, rate_hz: 10 }
  - { name: lidar, rate_hz: 20 }
