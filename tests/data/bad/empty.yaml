# expect: the spec is empty
