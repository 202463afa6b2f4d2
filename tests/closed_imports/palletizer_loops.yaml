# The joint that closes the palletizer's parallelogram (palletizer_tree.urdf): the
# rod-lever joint, 1.1 m along the rod, on the lever's frame when every joint is 0.
loops:
  - joint: rod_lever
    type: revolute
    parent: rod
    child: lever
    origin: {xyz: [1.1, 0.0, 0.0]}
    child_origin: {xyz: [0, 0, 0]}
    axis: [0, 0, 1]
