# expect: :4:
name: x
modules:
  - { name: a, name: b }
