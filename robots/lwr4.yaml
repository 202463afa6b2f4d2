# KUKA LWR 4, seven revolute joints (redundant), in Khalil notation.
name: lwr4
title: KUKA LWR 4
source: KUKA LWR 4 kinematics (r3 = 0.4 m, r5 = 0.39 m)
constants:
  RL3: 0.4
  RL5: 0.39
frames:
  - {j: 1, alpha: 0,     r: 0}
  - {j: 2, alpha: pi/2,  r: 0}
  - {j: 3, alpha: -pi/2, r: RL3}
  - {j: 4, alpha: -pi/2, r: 0}
  - {j: 5, alpha: pi/2,  r: RL5}
  - {j: 6, alpha: pi/2,  r: 0}
  - {j: 7, alpha: -pi/2, r: 0}
igm:
  fixed: [3]   # the redundant joint: an input of the IGM (course remark 1)
