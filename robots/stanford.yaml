# Stanford arm: R-R-P carrier (prismatic third joint) and a spherical wrist.
name: stanford
title: Stanford arm
source: Khalil & Dombre, Stanford manipulator table
constants:
  RL2: 0.1
frames:
  - {j: 1, sigma: 0, alpha: 0,     d: 0, theta: q1, r: 0}
  - {j: 2, sigma: 0, alpha: -pi/2, d: 0, theta: q2, r: RL2}
  - {j: 3, sigma: 1, alpha: pi/2,  d: 0, theta: 0,  r: q3, limits: [0.2, 1.0]}
  - {j: 4, sigma: 0, alpha: 0,     d: 0, theta: q4, r: 0}
  - {j: 5, sigma: 0, alpha: -pi/2, d: 0, theta: q5, r: 0}
  - {j: 6, sigma: 0, alpha: pi/2,  d: 0, theta: q6, r: 0}
