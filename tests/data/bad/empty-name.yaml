# expect: the spec's `name` is empty
name: ""
modules:
  - { name: a }
