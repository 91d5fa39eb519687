# expect: has `phase_s` but no `rate_hz`
name: x
modules:
  - { name: a, phase_s: 0.01 }
