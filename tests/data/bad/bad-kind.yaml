# expect: did you mean `temporal`
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: 10 }
tests:
  - { name: t, between: [a, a], lag: 1, kind: temporl }
