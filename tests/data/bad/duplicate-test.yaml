# expect: a second test is named `t`
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: 10 }
  - { name: b, rate_hz: 10 }
tests:
  - { name: t, between: [a, b] }
  - { name: t, tester: a, tested: b }
