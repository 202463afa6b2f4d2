# expect: 5:23: frames[2].theta: a fixed frame (sigma = 2) has no joint variable, but theta uses q2
name: r
frames:
  - {alpha: 0}
  - {sigma: 2, theta: q2}
