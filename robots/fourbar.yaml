# Planar four-bar linkage (crank-rocker): the crank (joint 1) is driven, the coupler and
# the rocker follow. The loop is cut at the coupler-rocker joint: the equivalent tree is
# crank + coupler (frames 1, 2) and the rocker (frame 3, on the ground at 0.3 m); frame 4
# is fixed on the rocker at the cut joint, and the cut frame 5, carried by the coupler,
# closes on it. Lengths: crank 0.1 m, coupler 0.25 m, rocker 0.2 m, ground 0.3 m (Grashof:
# the crank turns fully). At q = 0 the crank lies along x0; the theta offsets of the
# coupler and the rocker assemble the loop there.
name: fourbar
title: Planar four-bar linkage (crank-rocker)
source: Khalil & Dombre, closed chains (equivalent tree and cut joint)
gravity: [0, -9.81, 0]
frames:
  - {j: 1, ant: 0, sigma: 0, mu: 1, alpha: 0, d: 0, theta: q1}
  - {j: 2, ant: 1, sigma: 0, mu: 0, alpha: 0, d: 0.1, theta: q2 + 0.8956647938578651}
  - {j: 3, ant: 0, sigma: 0, mu: 0, alpha: 0, d: 0.3, theta: q3 + 1.79132958771573}
  - {j: 4, ant: 3, sigma: 2, alpha: 0, d: 0.2, theta: 0,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}
  - {j: 5, ant: 2, sigma: 0, alpha: 0, d: 0.25, theta: q5, closes: 4}
