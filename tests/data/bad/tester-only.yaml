# expect: needs either `tester` and `tested`, or `between`
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: 10 }
tests:
  - { name: t, tester: a }
