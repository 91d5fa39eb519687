# expect: `between` needs exactly two modules, found 1
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: 10 }
tests:
  - { name: t, between: [a] }
