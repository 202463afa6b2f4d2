# Imported by symgen from a URDF: frames by the common perpendiculars of the joint
# axes at q = 0 (Khalil-Kleinfinger), inertia about O_j in frame j.
name: solo12
title: solo (imported from URDF, base_link to FL_FOOT, FR_FOOT, HL_FOOT, HR_FOOT)
source: symgen import-urdf solo12.urdf --base base_link --tips FL_FOOT,FR_FOOT,HL_FOOT,HR_FOOT --floating
gravity: [0, 0, -9.81]
base: floating
base_inertia: {XX: 0.00578574, XY: 0, XZ: 0, YY: 0.01938108, YZ: 0, ZZ: 0.02476124, MX: 0, MY: 0, MZ: 0,
  M: 1.16115091}
frames:
- j: 1
  ant: 0
  gamma: pi/2
  b: 0
  label: FL_HAA
  sigma: 0
  alpha: pi/2
  d: 0.0875
  theta: q1 + pi/2
  r: 0.1946
  inertia: {XX: 0.001346088624323094, XY: 0, XZ: 0, YY: 0.001332094779323094, YZ: -0.00016362015784149997,
    ZZ: 4.5093845000000035e-05, MX: 0, MY: -0.0014853845, MZ: -0.01169101578415, M: 0.14853845, IA: 0,
    FS: 0, FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 2
  ant: 1
  label: FL_HFE
  sigma: 0
  alpha: pi/2
  d: 0
  theta: q2 - pi
  r: 0
  inertia: {XX: 0.00019553235627738856, XY: 1.609852873477455e-07, XZ: -0.0004367051007660412, YY: 0.0014965271074356761,
    YZ: 6.823068516838894e-08, ZZ: 0.0013320948074879004, MX: 0.01169101578415, MY: -2.0453744564999998e-06,
    MZ: 0.004955024340478499, M: 0.14853845, IA: 0, FS: 0, FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 3
  ant: 2
  label: FL_KFE
  sigma: 0
  alpha: 0
  d: 0.16
  theta: q3 - pi/2
  r: 0.05945
  inertia: {XX: 0.000542299690016479, XY: 0, XZ: 0, YY: 2.6904686993121947e-06, YZ: -2.7113266243451564e-06,
    ZZ: 0.0005426192213171668, MX: 0, MY: 0.0038482516772413004, MZ: -3.7932932356002125e-06, M: 0.03763607,
    IA: 0, FS: 0, FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 4
  ant: 0
  gamma: -pi/2
  b: 0
  label: FR_HAA
  sigma: 0
  alpha: -pi/2
  d: 0.0875
  theta: q4 - pi/2
  r: 0.1946
  inertia: {XX: 0.001346088624323094, XY: 0, XZ: 0, YY: 0.001332094779323094, YZ: 0.00016362015784149997,
    ZZ: 4.5093845000000035e-05, MX: 0, MY: 0.0014853845, MZ: -0.01169101578415, M: 0.14853845, IA: 0,
    FS: 0, FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 5
  ant: 4
  label: FR_HFE
  sigma: 0
  alpha: pi/2
  d: 0
  theta: q5 - pi
  r: 0
  inertia: {XX: 0.00019553235627738856, XY: -1.609852873477455e-07, XZ: 0.0004367051007660412, YY: 0.0014965271074356761,
    YZ: 6.823068516838894e-08, ZZ: 0.0013320948074879004, MX: 0.01169101578415, MY: 2.0453744564999998e-06,
    MZ: -0.004955024340478499, M: 0.14853845, IA: 0, FS: 0, FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 6
  ant: 5
  label: FR_KFE
  sigma: 0
  alpha: 0
  d: 0.16
  theta: q6 - pi/2
  r: -0.05945
  inertia: {XX: 0.000542299690016479, XY: 0, XZ: 0, YY: 2.6904686993121947e-06, YZ: 2.7113266243451564e-06,
    ZZ: 0.0005426192213171668, MX: 0, MY: 0.0038482516772413004, MZ: 3.7932932356002125e-06, M: 0.03763607,
    IA: 0, FS: 0, FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 7
  ant: 0
  gamma: pi/2
  b: 0
  label: HL_HAA
  sigma: 0
  alpha: pi/2
  d: 0.0875
  theta: q7 + pi/2
  r: -0.1946
  inertia: {XX: 0.001346088624323094, XY: 0, XZ: 0, YY: 0.001332094779323094, YZ: 7.020015784149999e-05,
    ZZ: 4.5093845000000035e-05, MX: 0, MY: -0.0014853845, MZ: 0.01169101578415, M: 0.14853845, IA: 0,
    FS: 0, FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 8
  ant: 7
  label: HL_HFE
  sigma: 0
  alpha: pi/2
  d: 0
  theta: q8 - pi
  r: 0
  inertia: {XX: 0.00019553235627738856, XY: 1.609852873477455e-07, XZ: -0.0004367051007660412, YY: 0.0014965271074356761,
    YZ: 6.823068516838894e-08, ZZ: 0.0013320948074879004, MX: 0.01169101578415, MY: -2.0453744564999998e-06,
    MZ: 0.004955024340478499, M: 0.14853845, IA: 0, FS: 0, FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 9
  ant: 8
  label: HL_KFE
  sigma: 0
  alpha: 0
  d: 0.16
  theta: q9 - pi/2
  r: 0.05945
  inertia: {XX: 0.000542299690016479, XY: 0, XZ: 0, YY: 2.6904686993121947e-06, YZ: -2.7113266243451564e-06,
    ZZ: 0.0005426192213171668, MX: 0, MY: 0.0038482516772413004, MZ: -3.7932932356002125e-06, M: 0.03763607,
    IA: 0, FS: 0, FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 10
  ant: 0
  gamma: -pi/2
  b: 0
  label: HR_HAA
  sigma: 0
  alpha: -pi/2
  d: 0.0875
  theta: q10 - pi/2
  r: -0.1946
  inertia: {XX: 0.001346088624323094, XY: 0, XZ: 0, YY: 0.001332094779323094, YZ: -7.020015784149999e-05,
    ZZ: 4.5093845000000035e-05, MX: 0, MY: 0.0014853845, MZ: 0.01169101578415, M: 0.14853845, IA: 0, FS: 0,
    FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 11
  ant: 10
  label: HR_HFE
  sigma: 0
  alpha: pi/2
  d: 0
  theta: q11 - pi
  r: 0
  inertia: {XX: 0.00019553235627738856, XY: -1.609852873477455e-07, XZ: 0.0004367051007660412, YY: 0.0014965271074356761,
    YZ: 6.823068516838894e-08, ZZ: 0.0013320948074879004, MX: 0.01169101578415, MY: 2.0453744564999998e-06,
    MZ: -0.004955024340478499, M: 0.14853845, IA: 0, FS: 0, FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 12
  ant: 11
  label: HR_KFE
  sigma: 0
  alpha: 0
  d: 0.16
  theta: q12 - pi/2
  r: -0.05945
  inertia: {XX: 0.000542299690016479, XY: 0, XZ: 0, YY: 2.6904686993121947e-06, YZ: 2.7113266243451564e-06,
    ZZ: 0.0005426192213171668, MX: 0, MY: 0.0038482516772413004, MZ: 3.7932932356002125e-06, M: 0.03763607,
    IA: 0, FS: 0, FV: 0}
  limits: [-10.0, 10.0]
  kv: 1000.0
- j: 13
  ant: 3
  label: FL_FOOT
  sigma: 2
  alpha: pi/2
  d: 0
  theta: 0
  r: -0.16
  inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}
- j: 14
  ant: 6
  label: FR_FOOT
  sigma: 2
  alpha: pi/2
  d: 0
  theta: 0
  r: -0.16
  inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}
- j: 15
  ant: 9
  label: HL_FOOT
  sigma: 2
  alpha: pi/2
  d: 0
  theta: 0
  r: -0.16
  inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}
- j: 16
  ant: 12
  label: HR_FOOT
  sigma: 2
  alpha: pi/2
  d: 0
  theta: 0
  r: -0.16
  inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}
