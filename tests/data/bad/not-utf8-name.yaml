# expect: not valid UTF-8
name: Ã(
