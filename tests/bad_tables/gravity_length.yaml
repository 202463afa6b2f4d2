# expect: 3:10: gravity: expected a list of 3 components [gx, gy, gz] in frame 0
name: r
gravity: [0, -9.81]
frames:
  - {alpha: 0}
