# Test table: a floating base (base: floating) carrying two branches, one with a prismatic
# joint, branch frames placed by gamma and b, general twists and numeric, physically
# consistent inertia (base link included). The floating-base models (idm_floating,
# inertia_floating, ddm_floating, com_floating) are checked against Pinocchio with a
# free-flyer root joint; the fixed-base models run on it like on every table.
name: floating_tree
title: floating base with two branches
base: floating
gravity: [0, 0, -9.81]
base_inertia: {XX: 0.12, XY: 0.004, XZ: -0.003, YY: 0.15, YZ: 0.002, ZZ: 0.2, MX: 0.3, MY: -0.1, MZ: 0.05, M: 6.0}
frames:
  - {j: 1, ant: 0, sigma: 0, gamma: 0.3, b: 0.1, alpha: pi/2, d: 0.2, theta: q1, r: 0.05,
     inertia: {XX: 0.0129, XY: -0.000154, XZ: 0.00215, YY: 0.020439, YZ: -0.00253, ZZ: 0.014661, MX: 0.05, MY: 0.01, MZ: 0.02, M: 2.0, IA: 0.01, FS: 0.1, FV: 0.2}}
  - {j: 2, ant: 1, sigma: 0, alpha: -pi/3, d: 0.3, theta: q2 - pi/2, r: 0,
     inertia: {XX: 0.010956, XY: 0.001715, XZ: -0.001415, YY: 0.020238, YZ: 0.001797, ZZ: 0.020581, MX: 0.099, MY: -0.0195, MZ: 0.03, M: 1.5, IA: 0.02, FS: 0.1, FV: 0.15}}
  - {j: 3, ant: 0, sigma: 0, gamma: -0.4, b: -0.1, alpha: -pi/2, d: 0.2, theta: q3, r: 0,
     inertia: {XX: 0.006512, XY: -0.000894, XZ: 0.000785, YY: 0.005413, YZ: 0.000462, ZZ: 0.005874, MX: 0.01, MY: 0.02, MZ: -0.03, M: 1.0, IA: 0.1, FS: 0.2, FV: 0.3}}
  - {j: 4, ant: 3, sigma: 1, alpha: pi/4, d: 0.1, theta: 0.2, r: q4 + 0.05,
     inertia: {XX: 0.001446, XY: -0.000117, XZ: -0.000164, YY: 0.00142, YZ: 0.000206, ZZ: 0.001334, MX: 0.005, MY: 0, MZ: 0.01, M: 0.5, IA: 0.005, FS: 0.05, FV: 0.05}}
