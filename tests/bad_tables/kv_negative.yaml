# expect: 4:10: frames[1].kv: must be positive, got -2
name: r
frames:
  - {kv: -2}
