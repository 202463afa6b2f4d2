# Planar five-bar linkage: two actuated joints on the ground (1 at the origin, 3 at 0.2 m
# along x0), two passive elbows (2 and 4) and the cut joint where the two distal links
# meet. Frame 5 is fixed on link 4 at the cut joint; the cut frame 6, carried by link 2,
# closes on it. Proximal links 0.25 m, distal links 0.3 m. At q = 0 both proximal links
# point along y0 and the loop is assembled elbows-out (the theta offsets of 2 and 4).
# Within the limits the loop is always assembled and the elbows never cross.
name: fivebar
title: Planar five-bar linkage (two actuated joints)
source: Khalil & Dombre, closed chains (equivalent tree and cut joint)
gravity: [0, -9.81, 0]
frames:
  - {j: 1, ant: 0, sigma: 0, mu: 1, alpha: 0, d: 0, theta: q1 + pi/2, limits: [-0.3, 0.6]}
  - {j: 2, ant: 1, sigma: 0, mu: 0, alpha: 0, d: 0.25, theta: q2 - 0.3398369094541218}
  - {j: 3, ant: 0, sigma: 0, mu: 1, alpha: 0, d: 0.2, theta: q3 + pi/2, limits: [-0.6, 0.3]}
  - {j: 4, ant: 3, sigma: 0, mu: 0, alpha: 0, d: 0.25, theta: q4 + 0.3398369094541220}
  - {j: 5, ant: 4, sigma: 2, alpha: 0, d: 0.3, theta: 0,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}
  - {j: 6, ant: 2, sigma: 0, alpha: 0, d: 0.3, theta: q6, closes: 5}
