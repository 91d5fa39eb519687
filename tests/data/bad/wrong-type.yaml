# expect: :5:
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: fast }
