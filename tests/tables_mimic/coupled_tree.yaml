# A tree with coupled (mimic) joints, for tests/test_mimic.py: a turret (q1), an arm whose
# elbow follows the shoulder through a belt with a ratio and an offset (q3 = -0.5 q2 + 0.3),
# a wrist (q4), and a prismatic two-finger gripper on the wrist whose second finger follows
# the first in the opposite direction (q6 = -q5). Inertia left symbolic (random consistent
# bodies in the tests), friction and rotor inertia included on the mimic joints too.
name: coupled_tree
constants: {D2: 0.35, D3: 0.3, R4: 0.05, B6: 0.02, K3: -0.5}
frames:
  - {j: 1, sigma: 0, alpha: 0, d: 0, theta: q1, r: 0.1}
  - {j: 2, sigma: 0, alpha: pi/2, d: 0, theta: q2 + pi/2, r: 0}
  - {j: 3, sigma: 0, alpha: 0, d: D2, theta: q3, r: 0,
     mimic: {joint: 2, multiplier: K3, offset: 0.3}}
  - {j: 4, sigma: 0, alpha: -pi/2, d: D3, theta: q4, r: R4, label: wrist}
  - {j: 5, sigma: 1, alpha: pi/2, d: 0, theta: 0, r: q5 + 0.01, label: finger_a}
  - {j: 6, ant: 4, sigma: 1, gamma: pi, b: B6, alpha: pi/2, d: 0, theta: 0, r: q6 + 0.01,
     label: finger_b, mimic: {joint: finger_a, multiplier: -1}}
  - {j: 7, ant: 6, sigma: 2, alpha: 0, d: 0.01, theta: 0, r: 0.04, label: pad_b}
  - {j: 8, ant: 5, sigma: 2, alpha: 0, d: 0.01, theta: 0, r: 0.04, label: pad_a}
E: {r: 0.02}
