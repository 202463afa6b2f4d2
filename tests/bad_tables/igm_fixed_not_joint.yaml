# expect: 6:15: igm.fixed[0]: frame 4 is not a joint
name: r
frames:
  - {j: 1}
  - {j: 2, alpha: pi/2}
igm: {fixed: [4]}
