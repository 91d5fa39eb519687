# expect: :3:
name: x
modules: [
