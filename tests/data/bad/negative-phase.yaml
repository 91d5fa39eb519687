# expect: `phase_s` must be in
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: 10, phase_s: -0.01 }
