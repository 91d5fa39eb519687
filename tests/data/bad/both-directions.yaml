# expect: has both `between` and `tester` and `tested`
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: 10 }
  - { name: b, rate_hz: 10 }
tests:
  - { name: t, tester: a, tested: b, between: [a, b] }
