# expect: positive, finite number of seconds
name: x
window: { seconds: -1 }
modules:
  - { name: a, rate_hz: 10 }
