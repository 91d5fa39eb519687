# expect: `rate_hz` must be a positive
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: 0 }
