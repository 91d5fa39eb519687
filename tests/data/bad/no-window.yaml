# expect: no `window`
name: x
modules:
  - { name: a, rate_hz: 10 }
