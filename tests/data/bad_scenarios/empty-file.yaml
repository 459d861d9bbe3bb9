# expect: (top level)
