# expect: 5:18: frames[1].inertia.M: mass must not be negative
name: r
frames:
  - alpha: 0
    inertia: {M: -3.0}
