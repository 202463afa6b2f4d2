# expect: 4:23: frames[1].theta: a prismatic joint has its variable in r, not in theta (set sigma = 0 for a revolute joint)
name: r
frames:
  - {sigma: 1, theta: q1, r: 0.5}
