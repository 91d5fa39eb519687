name: x
modules:
  - { name: "aÿ" }
