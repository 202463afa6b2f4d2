# Test table: the RX-90's structure with joint offsets of pi/2 on q2 and q3, a pi/4 tool
# twist and an upper arm longer than the forearm (D3 != RL4, so that a swap of the two
# cannot go unseen). Its IGM writes q_current -/+ pi/2: strict C99 must still compile it.
name: rx90_offsets
title: RX-90 structure with pi/2 joint offsets
constants:
  D3: 0.45
  RL4: 0.52
frames:
  - {j: 1, sigma: 0, alpha: 0,     d: 0,  theta: q1, r: 0}
  - {j: 2, sigma: 0, alpha: pi/2,  d: 0,  theta: q2 - pi/2, r: 0}
  - {j: 3, sigma: 0, alpha: 0,     d: D3, theta: q3 + pi/2, r: 0}
  - {j: 4, sigma: 0, alpha: -pi/2, d: 0,  theta: q4, r: RL4}
  - {j: 5, sigma: 0, alpha: pi/2,  d: 0,  theta: q5, r: 0}
  - {j: 6, sigma: 0, alpha: -pi/2, d: 0,  theta: q6, r: 0}
E: {alpha: pi/4, r: 0.1}
kinematics:
  projections: [3]
