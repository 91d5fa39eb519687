# expect: `cost` must be a number, found a list
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: 10 }
  - { name: b, rate_hz: 10 }
tests:
  - { name: t, between: [a, b], cost: [4] }
