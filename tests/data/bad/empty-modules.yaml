# expect: lists no modules
name: x
modules: []
