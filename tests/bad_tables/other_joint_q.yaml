# expect: 5:23: frames[2].theta: q3 is the variable of joint 3, not of frame 2
name: r
frames:
  - {alpha: 0}
  - {alpha: 0, theta: q2 + q3}
