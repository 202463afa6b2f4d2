# expect: 2:7: name: 'double' is a C keyword
name: double
frames:
  - {alpha: 0}
