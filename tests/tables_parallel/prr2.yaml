# A planar 2-PRR parallel robot (test table): two actuated prismatic joints along x0 (the
# sliders at x = -0.2 and 0.2 m at q = 0), a passive revolute joint on each slider, links of
# 0.36 m meeting at the point C (the platform, a pin of 0.2 kg) on two virtual prismatic
# joints along x0 and y0. Each leg's distance equation is the quadratic of a prismatic
# joint that moves S (the revolute joint's centre) along a line; the DGM, two circles.
name: prr2
gravity: [0, -9.81, 0]
parallel: {platform: 3, coordinates: [1, 2]}
frames:
  - {j: 1, ant: 0, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, r: q1,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}
  - {j: 2, ant: 1, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, r: q2 + 0.2993325909419153,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}
  - {j: 3, ant: 2, sigma: 2, gamma: pi/2, alpha: pi/2,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0.2}}
  - {j: 4, ant: 0, sigma: 1, mu: 1, gamma: pi/2, alpha: pi/2, r: q4 - 0.2, limits: [-0.15, 0.15]}
  - {j: 5, ant: 4, mu: 0, alpha: -pi/2, theta: q5 - 0.5890309702162739}
  - {j: 6, ant: 0, sigma: 1, mu: 1, gamma: pi/2, alpha: pi/2, r: q6 + 0.2, limits: [-0.15, 0.15]}
  - {j: 7, ant: 6, mu: 0, alpha: -pi/2, theta: q7 + 0.589030970216274}
  - {j: 8, ant: 5, d: 0.36, theta: q8, closes: 3}
  - {j: 9, ant: 7, d: 0.36, theta: q9, closes: 3}
