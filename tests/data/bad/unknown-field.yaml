# expect: unknown field `colour`
name: x
window: { steps: 1 }
modules:
  - { name: lidar, rate_hz: 10, colour: red }
