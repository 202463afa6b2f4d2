# The ball joint of the R-S-U-R loop (rusr_tree.urdf): between the crank's end and
# the coupler, its frame given on both (they coincide when every joint is 0).
loops:
  - joint: ball
    type: spherical
    parent: crank
    child: coupler
    origin: {xyz: [0.1, 0.0, 0.0], rpy: [-1.3221906443323057, -1.0402788894992658, 1.2845662623658938]}
    child_origin: {xyz: [-0.34641016151377546, 0.05000000000000002, 0.0], rpy: [-1.5707963267948966, 0.0, -0.14334756890536537]}
actuated: [crank]
