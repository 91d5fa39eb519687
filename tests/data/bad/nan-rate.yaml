# expect: not NaN
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: .nan }
