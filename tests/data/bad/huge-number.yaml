# expect: beyond the largest number
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: 1e400 }
