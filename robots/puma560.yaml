# PUMA 560, geometry and inertia of Armstrong, Khatib & Burdick (1986), in Khalil notation.
#
# Inertia conversion (done once, numbers below): AKB give, per link j, the mass m, the centre
# of mass c = (cx, cy, cz) in frame j and the principal inertia Ic = diag(Ixx, Iyy, Izz) about
# the centre of mass. Khalil's parameters are about the origin O_j, in frame j:
#   XX = Ixx + m (cy^2 + cz^2)   YY = Iyy + m (cx^2 + cz^2)   ZZ = Izz + m (cx^2 + cy^2)
#   XY = -m cx cy   XZ = -m cx cz   YZ = -m cy cz   (parallel-axis theorem)
#   MX, MY, MZ = m cx, m cy, m cz  (first moments)
#   IA = N^2 Jm   (rotor inertia seen at the joint, course eq. [65]; gear ratio N, motor Jm)
# AKB report no friction: FS = FV = 0.
name: puma560
title: Unimation PUMA 560
source: Armstrong, Khatib, Burdick, "The explicit dynamic model and inertial parameters of the PUMA 560 arm", ICRA 1986
gravity: [0, 0, -9.81]
frames:
  - j: 1
    alpha: 0
    d: 0
    r: 0
    inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0.35, MX: 0, MY: 0, MZ: 0, M: 0,
              IA: 1.14076360437, FS: 0, FV: 0}
    limits: [-2.7925, 2.7925]
  - j: 2
    alpha: -pi/2
    d: 0
    r: 0.2435
    inertia: {XX: 0.1350808, XY: -0.0070992, XZ: 0.0189312, YY: 0.608912, YZ: 0.0016704,
              ZZ: 0.620084, MX: 1.1832, MY: 0.1044, MZ: -0.2784, M: 17.4,
              IA: 4.75424635803, FS: 0, FV: 0}
    limits: [-3.9270, 0.7854]
  - j: 3
    alpha: 0
    d: 0.4318
    r: -0.0934
    inertia: {XX: 0.0904608, XY: 0, XZ: 0, YY: 0.0134408, YZ: 0.004704, ZZ: 0.08952,
              MX: 0, MY: -0.336, MZ: 0.0672, M: 4.8, IA: 0.862425631247, FS: 0, FV: 0}
    limits: [-0.7854, 3.9270]
  - j: 4
    alpha: pi/2
    d: -0.0203
    r: 0.4331
    inertia: {XX: 0.00209602, XY: 0, XZ: 0, YY: 0.00209602, YZ: 0, ZZ: 0.0013,
              MX: 0, MY: 0, MZ: -0.01558, M: 0.82, IA: 0.202353694374, FS: 0, FV: 0}
    limits: [-1.9199, 2.9671]
  - j: 5
    alpha: -pi/2
    d: 0
    r: 0
    inertia: {XX: 0.0003, XY: 0, XZ: 0, YY: 0.0003, YZ: 0, ZZ: 0.0004,
              MX: 0, MY: 0, MZ: 0, M: 0.34, IA: 0.181052127515, FS: 0, FV: 0}
    limits: [-1.7453, 1.7453]
  - j: 6
    alpha: pi/2
    d: 0
    r: 0
    inertia: {XX: 0.00024216, XY: 0, XZ: 0, YY: 0.00024216, YZ: 0, ZZ: 0.00004,
              MX: 0, MY: 0, MZ: 0.00288, M: 0.09, IA: 0.20582599086, FS: 0, FV: 0}
    limits: [-4.6426, 4.6426]
