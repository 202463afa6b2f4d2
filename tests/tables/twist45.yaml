# Test table: twists of pi/4 and 3*pi/4 (irrational cosines and sines, sqrt(2)/2 in the
# algebra), pi/2 offsets, a prismatic joint and numeric inertia. Every generated C function
# must compile as strict C99 (no M_SQRT1_2, M_PI_2, ...) and agree with Pinocchio. The
# inertia is physically consistent (a rotated principal inertia moved to O_j).
name: twist45
title: 4-joint arm with pi/4 twists
constants:
  L1: 0.3
  L2: 0.25
frames:
  - {j: 1, sigma: 0, alpha: 0,      d: 0,  theta: q1 + pi/2, r: 0.1,
     inertia: {XX: 0.0129, XY: -0.000154, XZ: 0.00215, YY: 0.020439, YZ: -0.00253, ZZ: 0.014661, MX: 0.05, MY: 0.01, MZ: 0.02, M: 2.0, IA: 0.01, FS: 0.1, FV: 0.2}}
  - {j: 2, sigma: 0, alpha: pi/4,   d: L1, theta: q2 - pi/2, r: 0,
     inertia: {XX: 0.010956, XY: 0.001715, XZ: -0.001415, YY: 0.020238, YZ: 0.001797, ZZ: 0.020581, MX: 0.099, MY: -0.0195, MZ: 0.03, M: 1.5, IA: 0.02, FS: 0.1, FV: 0.15}}
  - {j: 3, sigma: 1, alpha: 3*pi/4, d: L2, theta: pi/2, r: q3 + 0.05,
     inertia: {XX: 0.006512, XY: -0.000894, XZ: 0.000785, YY: 0.005413, YZ: 0.000462, ZZ: 0.005874, MX: 0.01, MY: 0.02, MZ: -0.03, M: 1.0, IA: 0.1, FS: 0.2, FV: 0.3}}
  - {j: 4, sigma: 0, alpha: -pi/4,  d: 0,  theta: q4, r: 0.05,
     inertia: {XX: 0.001446, XY: -0.000117, XZ: -0.000164, YY: 0.00142, YZ: 0.000206, ZZ: 0.001334, MX: 0.005, MY: 0, MZ: 0.01, M: 0.5, IA: 0.005, FS: 0.05, FV: 0.05}}
