# expect: 4:23: frames[1].theta: joint variable q1 missing: theta must be q1 plus an optional constant offset
name: r
frames:
  - {sigma: 0, theta: pi/2}
