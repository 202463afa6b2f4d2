# Clavel Delta robot, symgen's parallel form (README "Parallel robots"). Three legs at 0,
# 120, 240 degrees, each R-U-U: an actuated revolute joint on the base (radius 0.2 m, axis
# tangent to the base circle), an upper arm of 0.3 m, a universal joint at the elbow, a
# forearm of 0.8 m (the parallelogram modelled as one bar), a universal joint on the
# platform (radius 0.05 m); the universal joints' axes keep the platform parallel to the base.
# Frames 1-3: massless virtual prismatic joints along x0, y0, z0 whose coordinates are the
# platform centre's position (x = (px, py, pz), frame 0's axes); frame 4: the platform P
# (0.5 kg disc); frames 5-7: K_i on P at the legs' platform joints; frames 8-19: the legs
# (upper arm 0.4 kg with 5e-3 kg m^2 of rotor inertia, forearm 0.2 kg, the universal
# joints' zero-length links massless); frames 20-22: each leg's last revolute axis, the cut
# joint, closing on K_i. Every q = 0: arms horizontal, p = (0, 0, -0.6614).
# Written from tests/helpers/parallel_reference.py's Delta by tests/helpers/parallel_tables.py.
name: delta
title: Clavel Delta robot (three R-U-U legs, translational platform)
source: Clavel 1988; geometry and masses of tests/helpers/parallel_reference.py
gravity: [0, 0, -9.81]
parallel: {platform: 4, coordinates: [1, 2, 3]}
frames:
  - {j: 1, ant: 0, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, r: q1, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x1
  - {j: 2, ant: 1, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, r: q2, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x2
  - {j: 3, ant: 2, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, r: q3 - 0.6614378277661477, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x3
  - {j: 4, ant: 3, sigma: 2, alpha: 0, d: 0, inertia: {XX: 0.000329166667, XY: 0, XZ: 0, YY: 0.000329166667, YZ: 0, ZZ: 0.000625, MX: 0, MY: 0, MZ: 0, M: 0.5}}  # platform P
  - {j: 5, ant: 4, sigma: 2, gamma: pi, alpha: pi/2, d: -0.05, theta: 2.168202743440247, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_0 on P
  - {j: 6, ant: 4, sigma: 2, gamma: -pi/3, alpha: pi/2, d: -0.05, theta: 2.168202743440247, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_1 on P
  - {j: 7, ant: 4, sigma: 2, gamma: pi/3, alpha: pi/2, d: -0.05, theta: 2.168202743440247, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_2 on P
  - {j: 8, ant: 0, mu: 1, alpha: -pi/2, d: 0.2, theta: q8, inertia: {XX: 4.5e-05, XY: 0, XZ: 0, YY: 0.0120225, YZ: 0, ZZ: 0.0120225, MX: 0.06, MY: 0, MZ: 0, M: 0.4, IA: 0.005, FS: 0, FV: 0}}  # leg 0: actuator
  - {j: 9, ant: 8, mu: 0, alpha: 0, d: 0.3, theta: q9 - 0.973389910149546, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # elbow U (u)
  - {j: 10, ant: 9, mu: 0, alpha: pi/2, d: 0, theta: q10 + pi, inertia: {XX: 1e-05, XY: 0, XZ: 0, YY: 0.042671666667, YZ: 0, ZZ: 0.042671666667, MX: 0.08, MY: 0, MZ: 0, M: 0.2, IA: 0, FS: 0, FV: 0}}  # elbow U (b), forearm
  - {j: 11, ant: 10, mu: 0, alpha: 0, d: 0.8, theta: q11 + pi, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # platform U (b)
  - {j: 12, ant: 0, mu: 1, gamma: 2*pi/3, alpha: -pi/2, d: 0.2, theta: q12, inertia: {XX: 4.5e-05, XY: 0, XZ: 0, YY: 0.0120225, YZ: 0, ZZ: 0.0120225, MX: 0.06, MY: 0, MZ: 0, M: 0.4, IA: 0.005, FS: 0, FV: 0}}  # leg 1: actuator
  - {j: 13, ant: 12, mu: 0, alpha: 0, d: 0.3, theta: q13 - 0.973389910149546, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # elbow U (u)
  - {j: 14, ant: 13, mu: 0, alpha: pi/2, d: 0, theta: q14 + pi, inertia: {XX: 1e-05, XY: 0, XZ: 0, YY: 0.042671666667, YZ: 0, ZZ: 0.042671666667, MX: 0.08, MY: 0, MZ: 0, M: 0.2, IA: 0, FS: 0, FV: 0}}  # elbow U (b), forearm
  - {j: 15, ant: 14, mu: 0, alpha: 0, d: 0.8, theta: q15 + pi, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # platform U (b)
  - {j: 16, ant: 0, mu: 1, gamma: 4*pi/3, alpha: -pi/2, d: 0.2, theta: q16, inertia: {XX: 4.5e-05, XY: 0, XZ: 0, YY: 0.0120225, YZ: 0, ZZ: 0.0120225, MX: 0.06, MY: 0, MZ: 0, M: 0.4, IA: 0.005, FS: 0, FV: 0}}  # leg 2: actuator
  - {j: 17, ant: 16, mu: 0, alpha: 0, d: 0.3, theta: q17 - 0.973389910149546, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # elbow U (u)
  - {j: 18, ant: 17, mu: 0, alpha: pi/2, d: 0, theta: q18 + pi, inertia: {XX: 1e-05, XY: 0, XZ: 0, YY: 0.042671666667, YZ: 0, ZZ: 0.042671666667, MX: 0.08, MY: 0, MZ: 0, M: 0.2, IA: 0, FS: 0, FV: 0}}  # elbow U (b), forearm
  - {j: 19, ant: 18, mu: 0, alpha: 0, d: 0.8, theta: q19 + pi, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # platform U (b)
  - {j: 20, ant: 11, alpha: -pi/2, d: 0, theta: q20, closes: 5}  # cut: leg 0 on K_0
  - {j: 21, ant: 15, alpha: -pi/2, d: 0, theta: q21, closes: 6}  # cut: leg 1 on K_1
  - {j: 22, ant: 19, alpha: -pi/2, d: 0, theta: q22, closes: 7}  # cut: leg 2 on K_2
