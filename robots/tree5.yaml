# A tree: a torso joint carrying two arms. Arm A (frames 2, 3): a revolute joint and a
# prismatic one. Arm B starts on a branch frame placed on the torso by gamma and b (frame 4)
# and ends in a fixed tool frame (frame 6, sigma = 2, with gamma and b of its own). Every
# table feature the serial arms leave unused: ant, sigma = 2, gamma, b, and the Jacobian of
# an intermediate frame (kinematics: frames).
name: tree5
title: Torso with two arms (tree, fixed tool frame, gamma/b on the branch frames)
source: symgen test robot (lengths in m)
constants:
  L1: 0.3
  L2: 0.25
frames:
  - {j: 1, ant: 0, sigma: 0, alpha: 0, d: 0, theta: q1, r: 0.2}
  - {j: 2, ant: 1, sigma: 0, alpha: pi/2, d: 0.1, theta: q2, r: 0}
  - {j: 3, ant: 2, sigma: 1, alpha: pi/2, d: L1, theta: pi/2, r: q3 + 0.05, limits: [0, 0.3]}
  - {j: 4, ant: 1, sigma: 0, gamma: pi/2, b: 0.15, alpha: -pi/2, d: 0.1, theta: q4, r: 0}
  - {j: 5, ant: 4, sigma: 0, alpha: pi/2, d: L2, theta: q5 - pi/2, r: 0.05}
  - {j: 6, ant: 5, sigma: 2, gamma: 0.3, b: 0.05, alpha: 0, d: 0.1, theta: 0.2, r: 0.02}
kinematics:
  frames: [3]   # 0J3, the end of arm A (the models of frame 6 are the default)
