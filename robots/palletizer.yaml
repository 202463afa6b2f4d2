# Six-axis palletizing arm whose upper arm is driven through a parallelogram. On the
# turret (link 1), the motor of joint 2, coaxial with the shoulder joint 4, turns a crank
# (link 2, 0.3 m); the rod (link 3, 1.1 m, parallel to the lower arm) drives the lever of
# the upper arm (frame 6, fixed on link 5 at 0.3 m, parallel to the crank). The elbow
# (joint 5) and the rod joint (3) are passive; the parallelogram gives q5 = q2 - q4 and
# q3 = q4 - q2. The wrist (7, 8, 9) follows the RX-90's convention; frame 9 is the flange.
# The cut joint is the rod-lever joint: the cut frame 10, carried by the rod, closes on
# frame 6. Each branch's frames are numbered together (depth first), the flange last.
# Lower arm D5 = 1.1 m, shoulder offset 0.3 m, upper arm RL7 = 1.2 m.
name: palletizer
title: Six-axis arm with a parallelogram-driven upper arm
source: Khalil & Dombre, closed chains (parallelogram loop)
constants: {D2: 0.3, D5: 1.1, LC: 0.3, D7: 0.2, RL7: 1.2}
frames:
  - {j: 1, ant: 0, sigma: 0, mu: 1, alpha: 0, d: 0, theta: q1}
  - {j: 2, ant: 1, sigma: 0, mu: 1, alpha: -pi/2, d: D2, theta: q2 + pi/2, limits: [-0.7, 0.7]}
  - {j: 3, ant: 2, sigma: 0, mu: 0, alpha: 0, d: LC, theta: q3 - pi/2}
  - {j: 4, ant: 1, sigma: 0, mu: 1, alpha: -pi/2, d: D2, theta: q4, limits: [-0.7, 0.7]}
  - {j: 5, ant: 4, sigma: 0, mu: 0, alpha: 0, d: D5, theta: q5}
  - {j: 6, ant: 5, sigma: 2, gamma: pi/2, alpha: 0, d: LC, theta: 0,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}
  - {j: 7, ant: 5, sigma: 0, mu: 1, alpha: pi/2, d: D7, r: RL7, theta: q7}
  - {j: 8, ant: 7, sigma: 0, mu: 1, alpha: -pi/2, theta: q8}
  - {j: 9, ant: 8, sigma: 0, mu: 1, alpha: pi/2, theta: q9}
  - {j: 10, ant: 3, sigma: 0, alpha: 0, d: D5, theta: q10, closes: 6}
