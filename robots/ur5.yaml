# Imported by symgen from a URDF: frames by the common perpendiculars of the joint
# axes at q = 0 (Khalil-Kleinfinger), inertia about O_j in frame j.
# note: numbers read as exact: angles moved by at most 4.9e-12 rad (to multiples of pi/2)
name: ur5
title: ur5 (imported from URDF, world to tool0)
source: symgen import-urdf ur5_robot.urdf --base world --tip tool0
gravity: [0, 0, -9.81]
frames:
- j: 1
  label: shoulder_pan_joint
  sigma: 0
  alpha: 0
  d: 0
  theta: q1
  r: 0
  inertia: {XX: 0.010267495893, XY: 0, XZ: 0, YY: 0.010267495893, YZ: 0, ZZ: 0.00666, MX: 0, MY: 0, MZ: 0,
    M: 3.7, IA: 0, FS: 0, FV: 0}
  limits: [-6.28318530718, 6.28318530718]
  kv: 3.15
- j: 2
  label: shoulder_lift_joint
  sigma: 0
  alpha: pi/2
  d: 0
  theta: q2 + pi
  r: 0
  inertia: {XX: 0.17000208244249995, XY: 0, XZ: -0.31925293400000004, YY: 1.0397965583525002, YZ: 0, ZZ: 0.88490187591,
    MX: 2.3500400000000004, MY: 0, MZ: 1.14018905, M: 8.393, IA: 0, FS: 0, FV: 0}
  limits: [-6.28318530718, 6.28318530718]
  kv: 3.15
- j: 3
  label: elbow_joint
  sigma: 0
  alpha: 0
  d: 0.425
  theta: q3
  r: 0
  inertia: {XX: 0.004688371187499985, XY: 0, XZ: -0.009185312499999999, YY: 0.1922241847435, YZ: 0, ZZ: 0.19163081355599998,
    MX: 0.56875, MY: 0, MZ: 0.036741249999999996, M: 2.275, IA: 0, FS: 0, FV: 0}
  limits: [-3.14159265359, 3.14159265359]
  kv: 3.15
- j: 4
  label: wrist_1_joint
  sigma: 0
  alpha: 0
  d: 0.39225
  theta: q4 + pi
  r: 0.10915
  inertia: {XX: 0.121715886531, XY: 0, XZ: 0, YY: 0.22996313100000002, YZ: 0, ZZ: 0.111172755531, MX: 0,
    MY: 0, MZ: -0.11336700000000001, M: 1.219, IA: 0, FS: 0, FV: 0}
  limits: [-6.28318530718, 6.28318530718]
  kv: 3.2
- j: 5
  label: wrist_2_joint
  sigma: 0
  alpha: pi/2
  d: 0
  theta: q5 - pi
  r: 0.09465
  inertia: {XX: 0.1220933163585, XY: 0, XZ: 0, YY: 0.1220933163585, YZ: 0, ZZ: 0.21942, MX: 0, MY: 0,
    MZ: -0.11537835, M: 1.219, IA: 0, FS: 0, FV: 0}
  limits: [-6.28318530718, 6.28318530718]
  kv: 3.2
- j: 6
  label: wrist_3_joint
  sigma: 0
  alpha: pi/2
  d: 0
  theta: q6
  r: 0
  inertia: {XX: 0.0171364731454, XY: 0, XZ: 0, YY: 0.033822, YZ: 0, ZZ: 0.0171364731454, MX: 0, MY: 0,
    MZ: 0, M: 0.1879, IA: 0, FS: 0, FV: 0}
  limits: [-6.28318530718, 6.28318530718]
  kv: 3.2
Z:
- [-1, 0, 0, 0]
- [0, -1, 0, 0]
- [0, 0, 1, 0.089159]
- [0, 0, 0, 1]
E:
- [-1, 0, 0, 0]
- [0, -1, 0, 0]
- [0, 0, 1, 0.0823]
- [0, 0, 0, 1]
