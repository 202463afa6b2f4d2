# expect: 6:31: kinematics.projections[1]: frame 7 does not exist (frames 0..2)
name: r
frames:
  - {alpha: 0}
  - {alpha: pi/2}
kinematics: {projections: [1, 7]}
