# expect: missing field `name`
modules:
  - { name: a }
