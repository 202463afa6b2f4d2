# expect: 4:13: frames[1].alpha: bad expression 'exp(1)': function 'exp' is not allowed (allowed: cos, sin, sqrt)
name: r
frames:
  - {alpha: exp(1)}
