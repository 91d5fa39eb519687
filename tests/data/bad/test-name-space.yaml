# expect: contains whitespace
name: x
modules:
  - { name: a }
  - { name: b }
tests:
  - { name: "a b", tester: a, tested: b }
