# expect: the name contains `@`
name: x
window: { steps: 2 }
modules:
  - { name: a@1, rate_hz: 10 }
