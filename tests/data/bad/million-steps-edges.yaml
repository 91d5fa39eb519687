# expect: --max-nodes
name: x
window: { steps: 1000000 }
modules:
  - { name: a, rate_hz: 10 }
  - { name: b, rate_hz: 10 }
  - { name: c, rate_hz: 10 }
tests:
  - { name: t, between: [a, b] }
