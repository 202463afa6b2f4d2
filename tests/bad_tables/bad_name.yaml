# expect: 2:7: name: must be a C identifier, got str '6axis'
name: 6axis
frames:
  - {alpha: 0}
