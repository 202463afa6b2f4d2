# Planar 3-RRR parallel robot (a horizontal stage: gravity along -z0, normal to the plane),
# symgen's parallel form (README "Parallel robots"). Three legs from base joints on a circle
# of 0.3 m at 90, 210, 330 degrees, each an actuated revolute joint, a proximal link of
# 0.2 m (0.5 kg, 2e-3 kg m^2 of rotor inertia), a passive elbow, a distal link of 0.2 m
# (0.3 kg) and a revolute joint on the platform (radius 0.06 m, 0.4 kg). Frames 1-3:
# massless virtual joints, prismatic along x0 and y0 and revolute about z0: x = (px, py,
# phi); frame 4: the platform P; frames 5-7: K_i on P at the platform joints; frames 8-13:
# the legs; frames 14-16: the platform joints (the cut joints) closing on K_i. Every q = 0:
# the platform centred, phi = 0, every elbow on the same side.
# Written from tests/helpers/parallel_reference.py's Planar3RRR by
# tests/helpers/parallel_tables.py.
name: planar3rrr
title: Planar 3-RRR parallel robot
source: Gosselin and Angeles 1990; geometry and masses of tests/helpers/parallel_reference.py
gravity: [0, 0, -9.81]
parallel: {platform: 4, coordinates: [1, 2, 3]}
frames:
  - {j: 1, ant: 0, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, r: q1, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x1
  - {j: 2, ant: 1, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, r: q2, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x2
  - {j: 3, ant: 2, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, theta: q3, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x3
  - {j: 4, ant: 3, sigma: 2, alpha: 0, d: 0, inertia: {XX: 0.000363333333, XY: 0, XZ: 0, YY: 0.000363333333, YZ: 0, ZZ: 0.00072, MX: 0, MY: 0, MZ: 0, M: 0.4}}  # platform P
  - {j: 5, ant: 4, sigma: 2, gamma: pi/2, alpha: 0, d: 0.06, theta: 2.2142974355881817, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_0 on P
  - {j: 6, ant: 4, sigma: 2, gamma: -5*pi/6, alpha: 0, d: 0.06, theta: 2.2142974355881817, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_1 on P
  - {j: 7, ant: 4, sigma: 2, gamma: -pi/6, alpha: 0, d: 0.06, theta: 2.2142974355881817, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_2 on P
  - {j: 8, ant: 0, mu: 1, gamma: pi/2, alpha: 0, d: 0.3, theta: q8 - 2.214297435588181, inertia: {XX: 3.6e-05, XY: 0, XZ: 0, YY: 0.006684666667, YZ: 0, ZZ: 0.006684666667, MX: 0.05, MY: 0, MZ: 0, M: 0.5, IA: 0.002, FS: 0, FV: 0}}  # leg 0: actuator A_0
  - {j: 9, ant: 8, mu: 0, alpha: 0, d: 0.2, theta: q9 - 1.8545904360032246, inertia: {XX: 2.16e-05, XY: 0, XZ: 0, YY: 0.0040108, YZ: 0, ZZ: 0.0040108, MX: 0.03, MY: 0, MZ: 0, M: 0.3, IA: 0, FS: 0, FV: 0}}  # elbow B_0
  - {j: 10, ant: 0, mu: 1, gamma: 7*pi/6, alpha: 0, d: 0.3, theta: q10 - 2.214297435588181, inertia: {XX: 3.6e-05, XY: 0, XZ: 0, YY: 0.006684666667, YZ: 0, ZZ: 0.006684666667, MX: 0.05, MY: 0, MZ: 0, M: 0.5, IA: 0.002, FS: 0, FV: 0}}  # leg 1: actuator A_1
  - {j: 11, ant: 10, mu: 0, alpha: 0, d: 0.2, theta: q11 - 1.8545904360032246, inertia: {XX: 2.16e-05, XY: 0, XZ: 0, YY: 0.0040108, YZ: 0, ZZ: 0.0040108, MX: 0.03, MY: 0, MZ: 0, M: 0.3, IA: 0, FS: 0, FV: 0}}  # elbow B_1
  - {j: 12, ant: 0, mu: 1, gamma: 11*pi/6, alpha: 0, d: 0.3, theta: q12 - 2.214297435588181, inertia: {XX: 3.6e-05, XY: 0, XZ: 0, YY: 0.006684666667, YZ: 0, ZZ: 0.006684666667, MX: 0.05, MY: 0, MZ: 0, M: 0.5, IA: 0.002, FS: 0, FV: 0}}  # leg 2: actuator A_2
  - {j: 13, ant: 12, mu: 0, alpha: 0, d: 0.2, theta: q13 - 1.8545904360032246, inertia: {XX: 2.16e-05, XY: 0, XZ: 0, YY: 0.0040108, YZ: 0, ZZ: 0.0040108, MX: 0.03, MY: 0, MZ: 0, M: 0.3, IA: 0, FS: 0, FV: 0}}  # elbow B_2
  - {j: 14, ant: 9, alpha: 0, d: 0.2, theta: q14, closes: 5}  # cut: leg 0 on K_0
  - {j: 15, ant: 11, alpha: 0, d: 0.2, theta: q15, closes: 6}  # cut: leg 1 on K_1
  - {j: 16, ant: 13, alpha: 0, d: 0.2, theta: q16, closes: 7}  # cut: leg 2 on K_2
