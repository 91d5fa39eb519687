# expect: --max-nodes
name: x
window: { steps: 100000000 }
modules:
  - { name: a, rate_hz: 10 }
  - { name: b, rate_hz: 100 }
