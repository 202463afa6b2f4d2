# expect: 4:13: frames[1].theta: must be q1 plus a constant offset (q = qc + q0), got 2*q1
name: r
frames:
  - {theta: 2*q1}
