# Planar five-bar linkage: two actuated joints on the ground (4 at the origin, 6 at 0.2 m
# along x0), two passive elbows (5 and 7), and the point C where the two distal links meet,
# described as a parallel robot (symgen's parallel form, README "Parallel robots"): C is the
# platform P (frame 3, a pin with its own body) carried by two massless virtual prismatic
# joints along x0 and y0 (frames 1 and 2: the coordinates x = (Cx, Cy)); each leg is a branch
# from the ground whose cut frame (8, 9), carried by its distal link, closes on P.
# Proximal links 0.25 m, distal links 0.3 m. At q = 0 both proximal links point along y0
# and the loop is assembled elbows-out (the theta offsets of 5 and 7, asin(1/3)), C at
# (0.1, 0.25 + 0.2 sqrt(2)). Within the limits the loop is always assembled and the elbows
# never cross.
name: fivebar
title: Planar five-bar linkage (two actuated joints)
source: Khalil & Dombre, closed chains (equivalent tree and cut joint)
gravity: [0, -9.81, 0]
parallel: {platform: 3, coordinates: [1, 2]}
frames:
  - {j: 1, ant: 0, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, r: q1 + 0.1, label: virtual x,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}
  - {j: 2, ant: 1, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, r: q2 + 0.25 + 0.2*sqrt(2),
     label: virtual y,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}
  - {j: 3, ant: 2, sigma: 2, gamma: pi/2, alpha: pi/2, d: 0, theta: 0, label: C}
  - {j: 4, ant: 0, sigma: 0, mu: 1, alpha: 0, d: 0, theta: q4 + pi/2, limits: [-0.3, 0.6]}
  - {j: 5, ant: 4, sigma: 0, mu: 0, alpha: 0, d: 0.25, theta: q5 - 0.3398369094541218}
  - {j: 6, ant: 0, sigma: 0, mu: 1, alpha: 0, d: 0.2, theta: q6 + pi/2, limits: [-0.6, 0.3]}
  - {j: 7, ant: 6, sigma: 0, mu: 0, alpha: 0, d: 0.25, theta: q7 + 0.3398369094541220}
  - {j: 8, ant: 5, sigma: 0, alpha: 0, d: 0.3, theta: q8, closes: 3}
  - {j: 9, ant: 7, sigma: 0, alpha: 0, d: 0.3, theta: q9, closes: 3}
