# expect: `lag` must be a whole number
name: x
window: { steps: 2 }
modules:
  - { name: a, rate_hz: 10 }
tests:
  - { name: t, between: [a, a], lag: -1 }
