# expect: must be a whole number >= 1
name: x
window: { steps: 2.5 }
modules:
  - { name: a, rate_hz: 10 }
