# expect: exactly one of `steps` or `seconds`
name: x
window: { steps: 2, seconds: 1 }
modules:
  - { name: a, rate_hz: 10 }
