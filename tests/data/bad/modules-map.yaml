# expect: :4:
name: x
modules:
  a: { rate_hz: 10 }
