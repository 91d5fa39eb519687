# expect: invalid floating point
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: 1e400 }
