# expect: unknown field `modlues`
name: x
modlues: []
