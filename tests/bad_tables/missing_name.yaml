# expect: 2:1: name: missing (a C identifier used as prefix of every generated symbol)
frames:
  - {alpha: 0}
