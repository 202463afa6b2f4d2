# Staubli RX-90, geometric parameters of the course's table 1 (Khalil & Dombre).
# Anthropomorphic RRR carrier and a spherical wrist (axes 4, 5, 6 concurrent).
name: rx90
title: Staubli RX-90
source: W. Khalil, E. Dombre, table 1 (example 1)
constants:
  D3: 0.45     # m, upper arm
  RL4: 0.45    # m, forearm
frames:
  #   sigma=0: revolute, theta = qj by default
  - {j: 1, sigma: 0, alpha: 0,     d: 0,  theta: q1, r: 0}
  - {j: 2, sigma: 0, alpha: pi/2,  d: 0,  theta: q2, r: 0}
  - {j: 3, sigma: 0, alpha: 0,     d: D3, theta: q3, r: 0}
  - {j: 4, sigma: 0, alpha: -pi/2, d: 0,  theta: q4, r: RL4}
  - {j: 5, sigma: 0, alpha: pi/2,  d: 0,  theta: q5, r: 0}
  - {j: 6, sigma: 0, alpha: -pi/2, d: 0,  theta: q6, r: 0}
kinematics:
  projections: [3]   # also generate 3J6, the course's example 5 (simplest projection)
