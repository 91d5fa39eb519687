# expect: exactly one of `steps` or `seconds`
name: x
window: {}
modules:
  - { name: a, rate_hz: 10 }
