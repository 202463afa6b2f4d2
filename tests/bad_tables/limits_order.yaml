# expect: 4:14: frames[1].limits: lower limit 1 must be below upper limit -1
name: r
frames:
  - {limits: [1, -1]}
