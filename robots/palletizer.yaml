# Six-axis palletizing arm whose upper arm is driven through a parallelogram: the motor of
# joint 5, on the turret (link 1) and coaxial with the shoulder joint 2, turns a crank
# (link 5, 0.3 m); the rod (link 6, 1.1 m, parallel to the lower arm) drives the lever of
# the upper arm (frame 4, fixed on link 3 at 0.3 m, parallel to the crank). Joint 3
# (elbow) and joint 6 (rod) are passive; the parallelogram gives q3 = q5 - q2 and
# q6 = q2 - q5. The wrist (7, 8, 9) follows the RX-90's convention; frame 9 is the flange.
# The cut joint is the rod-lever joint: the cut frame 10, carried by the rod, closes on
# frame 4. Lower arm D3 = 1.1 m, shoulder offset 0.3 m, upper arm RL7 = 1.2 m.
name: palletizer
title: Six-axis arm with a parallelogram-driven upper arm
source: Khalil & Dombre, closed chains (parallelogram loop)
constants: {D2: 0.3, D3: 1.1, LC: 0.3, D7: 0.2, RL7: 1.2}
frames:
  - {j: 1, ant: 0, sigma: 0, mu: 1, alpha: 0, d: 0, theta: q1}
  - {j: 2, ant: 1, sigma: 0, mu: 1, alpha: -pi/2, d: D2, theta: q2, limits: [-0.7, 0.7]}
  - {j: 3, ant: 2, sigma: 0, mu: 0, alpha: 0, d: D3, theta: q3}
  - {j: 4, ant: 3, sigma: 2, gamma: pi/2, alpha: 0, d: LC, theta: 0,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}
  - {j: 5, ant: 1, sigma: 0, mu: 1, alpha: -pi/2, d: D2, theta: q5 + pi/2, limits: [-0.7, 0.7]}
  - {j: 6, ant: 5, sigma: 0, mu: 0, alpha: 0, d: LC, theta: q6 - pi/2}
  - {j: 7, ant: 3, sigma: 0, mu: 1, alpha: pi/2, d: D7, r: RL7, theta: q7}
  - {j: 8, ant: 7, sigma: 0, mu: 1, alpha: -pi/2, theta: q8}
  - {j: 9, ant: 8, sigma: 0, mu: 1, alpha: pi/2, theta: q9}
  - {j: 10, ant: 6, sigma: 0, alpha: 0, d: D3, theta: q10, closes: 4}
