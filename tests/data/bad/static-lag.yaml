# expect: is static
name: x
modules:
  - { name: a }
  - { name: b }
tests:
  - { name: t, tester: a, tested: b, lag: 1 }
