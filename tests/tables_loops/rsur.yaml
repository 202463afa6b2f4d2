# Spatial R-S-U-R loop (a crank driving a rocker about a skew axis through a ball joint,
# a coupler and a universal joint). Ground pivot A along z0 at the origin: the crank
# (frame 1, driven, 0.1 m along x1). The ball joint S at the crank's end: three revolute
# joints with intersecting axes (frames 2, 3, 4: alpha = pi/2, d = 0, zero-length massless
# links), the coupler (0.35 m along x4, 1.2 kg) carried by frame 4. The universal joint U
# at the coupler's end: frames 5 and 6 (perpendicular intersecting axes), the rocker (0.2 m
# along x6, 0.8 kg) carried by frame 6. The rocker turns about the ground axis through
# D = (0.15, 0.3, 0.15) m along x0: frame 7, fixed on the ground, and the cut frame 8 (the
# rocker's pivot, carried by link 6, its axis parallel to z6) closes on it.
# 7 joints (the cut one included), one loop of 5 independent equations (revolute cut):
# one degree of freedom, 1 actuated joint, 5 passive joints. The theta offsets are the
# assembly at q1 = 0 with the best-conditioned passive Jacobian (solved numerically).
name: rsur
title: Spatial R-S-U-R loop
source: Khalil & Dombre, closed chains (spherical and universal joints as revolute joints)
gravity: [0, 0, -9.81]
frames:
  - {j: 1, ant: 0, mu: 1, alpha: 0, d: 0, theta: q1,
     inertia: {XX: 4.32e-05, XY: 0, XZ: 0, YY: 0.0020216, YZ: 0, ZZ: 0.0020216, MX: 0.03, MY: 0, MZ: 0, M: 0.6, IA: 0, FS: 0, FV: 0}}  # crank, driven
  - {j: 2, ant: 1, mu: 0, alpha: pi/2, d: 0.1, theta: q2 + 3.0164619885161983,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint S (1)
  - {j: 3, ant: 2, mu: 0, alpha: pi/2, d: 0, theta: q3 + 1.5006782983308948,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # S (2)
  - {j: 4, ant: 3, mu: 0, alpha: pi/2, d: 0, theta: q4 + 2.0789781743366067,
     inertia: {XX: 8.64e-05, XY: 0, XZ: 0, YY: 0.0490432, YZ: 0, ZZ: 0.0490432, MX: 0.21, MY: 0, MZ: 0, M: 1.2, IA: 0, FS: 0, FV: 0}}  # S (3), the coupler
  - {j: 5, ant: 4, mu: 0, alpha: pi/2, d: 0.35, theta: q5 + 0.14334756890536537,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # universal joint U (1)
  - {j: 6, ant: 5, mu: 0, alpha: pi/2, d: 0, theta: q6 - 1.9206940422285648,
     inertia: {XX: 5.76e-05, XY: 0, XZ: 0, YY: 0.010695466667, YZ: 0, ZZ: 0.010695466667, MX: 0.08, MY: 0, MZ: 0, M: 0.8, IA: 0, FS: 0, FV: 0}}  # U (2), the rocker
  - {j: 7, ant: 0, sigma: 2, gamma: pi/2, b: 0.15, alpha: pi/2, d: 0.3, theta: 0, r: 0.15,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # rocker pivot D, ground
  - {j: 8, ant: 6, alpha: 0, d: 0.2, theta: q8, closes: 7}  # cut: the rocker's pivot
