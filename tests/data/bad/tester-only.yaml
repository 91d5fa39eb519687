# expect: has `tester` but not `tested`
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: 10 }
tests:
  - { name: t, tester: a }
