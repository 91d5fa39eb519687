# expect: `rate_hz` must be a number, found the text `four`
name: x
window: { steps: 1 }
modules:
  - { name: a, rate_hz: "four" }
