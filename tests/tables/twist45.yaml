# Test table: twists of pi/4 and 3*pi/4 (irrational cosines and sines, sqrt(2)/2 in the
# algebra), pi/2 offsets, a prismatic joint and numeric inertia. Every generated C function
# must compile as strict C99 (no M_SQRT1_2, M_PI_2, ...) and agree with Pinocchio.
name: twist45
title: 4-joint arm with pi/4 twists
constants:
  L1: 0.3
  L2: 0.25
frames:
  - {j: 1, sigma: 0, alpha: 0,      d: 0,  theta: q1 + pi/2, r: 0.1,
     inertia: {XX: 0.02, XY: 0.001, XZ: 0, YY: 0.03, YZ: 0, ZZ: 0.04, MX: 0.05, MY: 0.01, MZ: 0.02, M: 2.0, IA: 0.01, FS: 0.1, FV: 0.2}}
  - {j: 2, sigma: 0, alpha: pi/4,   d: L1, theta: q2 - pi/2, r: 0,
     inertia: {XX: 0.03, XY: 0, XZ: 0.002, YY: 0.025, YZ: 0.001, ZZ: 0.02, MX: 0.1, MY: -0.02, MZ: 0.03, M: 1.5, IA: 0.02, FS: 0.1, FV: 0.15}}
  - {j: 3, sigma: 1, alpha: 3*pi/4, d: L2, theta: pi/2, r: q3 + 0.05,
     inertia: {XX: 0.01, XY: 0.0005, XZ: 0, YY: 0.012, YZ: 0, ZZ: 0.005, MX: 0.01, MY: 0.02, MZ: -0.03, M: 1.0, IA: 0.1, FS: 0.2, FV: 0.3}}
  - {j: 4, sigma: 0, alpha: -pi/4,  d: 0,  theta: q4, r: 0.05,
     inertia: {XX: 0.004, XY: 0, XZ: 0, YY: 0.005, YZ: 0.0002, ZZ: 0.003, MX: 0.005, MY: 0, MZ: 0.01, M: 0.5, IA: 0.005, FS: 0.05, FV: 0.05}}
