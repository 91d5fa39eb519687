# expect: :5:
name: x
modules:
  - { name: a }
tests: 7
