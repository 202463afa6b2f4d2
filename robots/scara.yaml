# SCARA, R-R-P-R: two parallel revolute axes, a vertical prismatic joint, a wrist roll.
name: scara
title: SCARA robot (R-R-P-R)
source: Khalil & Dombre, SCARA example (joint order R-R-P-R)
constants:
  D2: 0.4
  D3: 0.3
frames:
  - {j: 1, sigma: 0, alpha: 0, d: 0,  theta: q1, r: 0}
  - {j: 2, sigma: 0, alpha: 0, d: D2, theta: q2, r: 0}
  - {j: 3, sigma: 1, alpha: 0, d: D3, theta: 0,  r: q3, limits: [0, 0.3]}
  - {j: 4, sigma: 0, alpha: 0, d: 0,  theta: q4, r: 0}
igm:
  task: [Px, Py, Pz, sx, sy]   # position and rotation about z (course remark 2)
