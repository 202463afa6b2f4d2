# Imported by symgen from a URDF: frames by the common perpendiculars of the joint
# axes at q = 0 (Khalil-Kleinfinger), inertia about O_j in frame j.
# note: joint panda_finger_joint1 (prismatic) is off the chain: locked at 0, link panda_leftfinger merged into frame 7
# note: joint panda_finger_joint2 (prismatic) is off the chain: locked at 0, link panda_rightfinger merged into frame 7
name: panda
title: panda (imported from URDF, panda_link0 to panda_hand_tcp)
source: symgen import-urdf panda.urdf --base panda_link0 --tip panda_hand_tcp
gravity: [0, 0, -9.81]
frames:
- j: 1
  label: panda_joint1
  sigma: 0
  alpha: 0
  d: 0
  theta: q1
  r: 0
  inertia: {XX: 0.7146633690007234, XY: -0.00017908297444049997, XZ: -0.007689227891810001, YY: 0.7179564810773871,
    YZ: -0.019661580965898477, ZZ: 0.009213163777211224, MX: -0.0192614005, MY: -0.010343993404000001,
    MZ: -0.23670397208000002, M: 4.970684, IA: 0, FS: 0, FV: 0.003}
  limits: [-2.8973, 2.8973]
  kv: 2.175
- j: 2
  label: panda_joint2
  sigma: 0
  alpha: pi/2
  d: 0
  theta: q2 - pi
  r: 0
  inertia: {XX: 0.00850351162402155, XY: -0.00398335888393552, XZ: 0.01026110182100817, YY: 0.028124284712194955,
    YZ: 0.0007689361029464003, ZZ: 0.026534991901690206, MX: -0.002031994566, MY: -0.018579714719999998,
    MZ: 0.0022610063700000127, M: 0.646926, IA: 0, FS: 0, FV: 0.003}
  limits: [-1.7628, 1.7628]
  kv: 2.175
- j: 3
  label: panda_joint3
  sigma: 0
  alpha: pi/2
  d: 0
  theta: q3
  r: 0.316
  inertia: {XX: 0.05649492601407083, XY: -0.008248333140675744, XZ: -0.005487648106562256, YY: 0.052878381999606115,
    YZ: -0.004377257121839584, ZZ: 0.01824920229252011, MX: 0.088844724872, MY: 0.126729164208, MZ: -0.214708623208,
    M: 3.228604, IA: 0, FS: 0, FV: 0.003}
  limits: [-2.8973, 2.8973]
  kv: 2.175
- j: 4
  label: panda_joint4
  sigma: 0
  alpha: pi/2
  d: 0.0825
  theta: q4 - pi
  r: 0
  inertia: {XX: 0.06767727025085993, XY: 0.02771584317362585, XZ: -0.0039053550262761047, YY: 0.03239943042445133,
    YZ: 0.0016444875773692792, ZZ: 0.0775861490525396, MX: 0.19076837715, MY: -0.374644408005, MZ: 0.09850206933000008,
    M: 3.587895, IA: 0, FS: 0, FV: 0.003}
  limits: [-3.0718, -0.0698]
  kv: 2.175
- j: 5
  label: panda_joint5
  sigma: 0
  alpha: pi/2
  d: 0.0825
  theta: q5 - pi
  r: 0.384
  inertia: {XX: 0.03942757095803552, XY: -0.0015152444733270301, XZ: -0.004600245517563105, YY: 0.03146037232526039,
    YZ: 0.0021640520520981297, ZZ: 0.010869510762828563, MX: -0.014653732538, MY: 0.05034347249, MZ: -0.047121686402,
    M: 1.225946, IA: 0, FS: 0, FV: 0.003}
  limits: [-2.8973, 2.8973]
  kv: 2.61
- j: 6
  label: panda_joint6
  sigma: 0
  alpha: pi/2
  d: 0
  theta: q6
  r: 0
  inertia: {XX: 0.0024804603581707893, XY: 0.001524110902883315, XZ: -0.00010375891721868492, YY: 0.01056776613310695,
    YZ: 9.3569097314605e-05, ZZ: 0.011794560230238949, MX: 0.10024161669500001, MY: -0.023526756935, MZ: -0.017527158935000002,
    M: 1.666555, IA: 0, FS: 0, FV: 0.003}
  limits: [-0.0175, 3.7525]
  kv: 2.61
- j: 7
  label: panda_joint7
  sigma: 0
  alpha: pi/2
  d: 0.088
  theta: q7
  r: 0
  inertia: {XX: 0.03163334319094958, XY: 0.00039139128168424786, XZ: -0.0009653051699191118, YY: 0.029212399412428352,
    YZ: -0.001255536598272898, ZZ: 0.006684151967360948, MX: 0.002573605371338202, MY: 0.0020344399586617965,
    MZ: 0.15027794863399999, M: 1.495522, IA: 0, FS: 0, FV: 0.003}
  limits: [-2.8973, 2.8973]
  kv: 2.61
Z:
- [-1, 0, 0, 0]
- [0, -1, 0, 0]
- [0, 0, 1, 0.333]
- [0, 0, 0, 1]
E:
- [0.7071067811865476, 0.7071067811865475, 0, 0]
- [-0.7071067811865475, 0.7071067811865476, 0, 0]
- [0, 0, 1, 0.2104]
- [0, 0, 0, 1]
igm:
  fixed: [7]   # the redundant joint given as an input (course remark 1); Paul's method still
               # stalls on the offset wrist, so the generated IGM is the iterative one
