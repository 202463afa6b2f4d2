# expect: 4:13: frames[1].sigma: must be one of 0, 1, 2, got 3
name: r
frames:
  - {sigma: 3}
