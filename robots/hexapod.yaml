# 6-UPS Gough-Stewart platform, symgen's parallel form (README "Parallel robots"). Six legs,
# each a universal joint on the base (radius 0.6 m at -12, 12, 108, 132, 228, 252 degrees),
# an actuated prismatic joint along the leg (a stroke of +-0.25 m about its home length,
# 0.84 m) and a spherical joint on the platform (radius 0.35 m at -48, 48, 72, 168, 192, 288
# degrees). Frames 1-6: massless virtual joints, prismatic along x0, y0, z0 then revolute
# about z, y, x: x = (px, py, pz, psi, theta, phi), the platform centre and
# R = Rz(psi) Ry(theta) Rx(phi); frame 7: the platform P (15 kg disc); frames 8-13: K_i on P
# at the spherical joints; frames 14-43: the legs (cylinder 2 kg on the universal joint's
# second link, rod 1 kg on the prismatic joint, the zero-length links massless), the
# spherical joint's first two axes in the leg; frames 44-49: its third
# axis, the cut joint, closing on K_i. Every q = 0: p = (0, 0, 0.75), R = I.
# Written from tests/helpers/parallel_reference.py's GoughStewart by
# tests/helpers/parallel_tables.py.
name: hexapod
title: 6-UPS Gough-Stewart platform
source: Gough 1956, Stewart 1965; geometry and masses of tests/helpers/parallel_reference.py
gravity: [0, 0, -9.81]
parallel: {platform: 7, coordinates: [1, 2, 3, 4, 5, 6]}
frames:
  - {j: 1, ant: 0, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, r: q1, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x1
  - {j: 2, ant: 1, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, r: q2, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x2
  - {j: 3, ant: 2, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, r: q3 + 0.75, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x3
  - {j: 4, ant: 3, mu: 0, alpha: 0, d: 0, theta: q4, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x4
  - {j: 5, ant: 4, mu: 0, alpha: -pi/2, d: 0, theta: q5, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x5
  - {j: 6, ant: 5, mu: 0, gamma: pi/2, alpha: pi/2, d: 0, theta: q6, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # virtual x6
  - {j: 7, ant: 6, sigma: 2, gamma: -pi/2, alpha: pi/2, d: 0, theta: pi/2, inertia: {XX: 0.4605, XY: 0, XZ: 0, YY: 0.4605, YZ: 0, ZZ: 0.91875, MX: 0, MY: 0, MZ: 0, M: 15}}  # platform P
  - {j: 8, ant: 7, sigma: 2, gamma: 0.7330382858376183, alpha: pi/2, d: 0, theta: 2.0103441104557485, r: 0.35, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_0 on P
  - {j: 9, ant: 7, sigma: 2, gamma: 2.408554367752175, alpha: pi/2, d: 0, theta: 1.1312485431340447, r: 0.35, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_1 on P
  - {j: 10, ant: 7, sigma: 2, gamma: 2.827433388230814, alpha: pi/2, d: 0, theta: 2.0103441104557485, r: 0.35, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_2 on P
  - {j: 11, ant: 7, sigma: 2, gamma: -1.780235837034216, alpha: pi/2, d: 0, theta: 1.1312485431340449, r: 0.35, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_3 on P
  - {j: 12, ant: 7, sigma: 2, gamma: -1.361356816555577, alpha: pi/2, d: 0, theta: 2.0103441104557485, r: 0.35, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_4 on P
  - {j: 13, ant: 7, sigma: 2, gamma: 0.3141592653589792, alpha: pi/2, d: 0, theta: 1.1312485431340449, r: 0.35, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}  # K_5 on P
  - {j: 14, ant: 0, mu: 0, gamma: -0.20943951023931956, alpha: -pi/2, d: 0.6, theta: q14 + 1.1710801204227899, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # leg 0: U (1) at a_0
  - {j: 15, ant: 14, mu: 0, alpha: pi/2, d: 0, theta: q15 + 1.8182930558337704, inertia: {XX: 0.167466666667, XY: 0, XZ: 0, YY: 0.0016, YZ: 0, ZZ: 0.167466666667, MX: 0, MY: 0.5, MZ: 0, M: 2, IA: 0, FS: 0, FV: 0}}  # U (2), cylinder
  - {j: 16, ant: 15, sigma: 1, mu: 1, alpha: -pi/2, d: 0, r: q16 + 0.8397695293129669, limits: [-0.25, 0.25], inertia: {XX: 0.083489583333, XY: 0, XZ: 0, YY: 0.083489583333, YZ: 0, ZZ: 0.0003125, MX: 0, MY: 0, MZ: -0.25, M: 1, IA: 0, FS: 0, FV: 0}}  # prismatic (actuated), rod
  - {j: 17, ant: 16, mu: 0, alpha: 0, d: 0, theta: q17 + 0.8558445547497504, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (1)
  - {j: 18, ant: 17, mu: 0, alpha: pi/2, d: 0, theta: q18 + 1.7327502385979536, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (2)
  - {j: 19, ant: 0, mu: 0, gamma: 0.20943951023931956, alpha: -pi/2, d: 0.6, theta: q19 + 1.1710801204227899, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # leg 1: U (1) at a_1
  - {j: 20, ant: 19, mu: 0, alpha: pi/2, d: 0, theta: q20 + 1.3232995977560227, inertia: {XX: 0.167466666667, XY: 0, XZ: 0, YY: 0.0016, YZ: 0, ZZ: 0.167466666667, MX: 0, MY: 0.5, MZ: 0, M: 2, IA: 0, FS: 0, FV: 0}}  # U (2), cylinder
  - {j: 21, ant: 20, sigma: 1, mu: 1, alpha: -pi/2, d: 0, r: q21 + 0.8397695293129669, limits: [-0.25, 0.25], inertia: {XX: 0.083489583333, XY: 0, XZ: 0, YY: 0.083489583333, YZ: 0, ZZ: 0.0003125, MX: 0, MY: 0, MZ: -0.25, M: 1, IA: 0, FS: 0, FV: 0}}  # prismatic (actuated), rod
  - {j: 22, ant: 21, mu: 0, alpha: 0, d: 0, theta: q22 + 2.2857480988400427, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (1)
  - {j: 23, ant: 22, mu: 0, alpha: pi/2, d: 0, theta: q23 + 1.7327502385979536, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (2)
  - {j: 24, ant: 0, mu: 0, gamma: 1.8849555921538759, alpha: -pi/2, d: 0.6, theta: q24 + 1.1710801204227899, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # leg 2: U (1) at a_2
  - {j: 25, ant: 24, mu: 0, alpha: pi/2, d: 0, theta: q25 + 1.8182930558337704, inertia: {XX: 0.167466666667, XY: 0, XZ: 0, YY: 0.0016, YZ: 0, ZZ: 0.167466666667, MX: 0, MY: 0.5, MZ: 0, M: 2, IA: 0, FS: 0, FV: 0}}  # U (2), cylinder
  - {j: 26, ant: 25, sigma: 1, mu: 1, alpha: -pi/2, d: 0, r: q26 + 0.839769529312967, limits: [-0.25, 0.25], inertia: {XX: 0.083489583333, XY: 0, XZ: 0, YY: 0.083489583333, YZ: 0, ZZ: 0.0003125, MX: 0, MY: 0, MZ: -0.25, M: 1, IA: 0, FS: 0, FV: 0}}  # prismatic (actuated), rod
  - {j: 27, ant: 26, mu: 0, alpha: 0, d: 0, theta: q27 + 0.8558445547497504, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (1)
  - {j: 28, ant: 27, mu: 0, alpha: pi/2, d: 0, theta: q28 + 1.7327502385979536, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (2)
  - {j: 29, ant: 0, mu: 0, gamma: 2.303834612632515, alpha: -pi/2, d: 0.6, theta: q29 + 1.1710801204227899, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # leg 3: U (1) at a_3
  - {j: 30, ant: 29, mu: 0, alpha: pi/2, d: 0, theta: q30 + 1.3232995977560227, inertia: {XX: 0.167466666667, XY: 0, XZ: 0, YY: 0.0016, YZ: 0, ZZ: 0.167466666667, MX: 0, MY: 0.5, MZ: 0, M: 2, IA: 0, FS: 0, FV: 0}}  # U (2), cylinder
  - {j: 31, ant: 30, sigma: 1, mu: 1, alpha: -pi/2, d: 0, r: q31 + 0.839769529312967, limits: [-0.25, 0.25], inertia: {XX: 0.083489583333, XY: 0, XZ: 0, YY: 0.083489583333, YZ: 0, ZZ: 0.0003125, MX: 0, MY: 0, MZ: -0.25, M: 1, IA: 0, FS: 0, FV: 0}}  # prismatic (actuated), rod
  - {j: 32, ant: 31, mu: 0, alpha: 0, d: 0, theta: q32 + 2.2857480988400427, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (1)
  - {j: 33, ant: 32, mu: 0, alpha: pi/2, d: 0, theta: q33 + 1.7327502385979534, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (2)
  - {j: 34, ant: 0, mu: 0, gamma: 3.9793506945470716, alpha: -pi/2, d: 0.6, theta: q34 + 1.1710801204227899, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # leg 4: U (1) at a_4
  - {j: 35, ant: 34, mu: 0, alpha: pi/2, d: 0, theta: q35 + 1.8182930558337704, inertia: {XX: 0.167466666667, XY: 0, XZ: 0, YY: 0.0016, YZ: 0, ZZ: 0.167466666667, MX: 0, MY: 0.5, MZ: 0, M: 2, IA: 0, FS: 0, FV: 0}}  # U (2), cylinder
  - {j: 36, ant: 35, sigma: 1, mu: 1, alpha: -pi/2, d: 0, r: q36 + 0.839769529312967, limits: [-0.25, 0.25], inertia: {XX: 0.083489583333, XY: 0, XZ: 0, YY: 0.083489583333, YZ: 0, ZZ: 0.0003125, MX: 0, MY: 0, MZ: -0.25, M: 1, IA: 0, FS: 0, FV: 0}}  # prismatic (actuated), rod
  - {j: 37, ant: 36, mu: 0, alpha: 0, d: 0, theta: q37 + 0.8558445547497504, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (1)
  - {j: 38, ant: 37, mu: 0, alpha: pi/2, d: 0, theta: q38 + 1.7327502385979534, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (2)
  - {j: 39, ant: 0, mu: 0, gamma: 4.39822971502571, alpha: -pi/2, d: 0.6, theta: q39 + 1.1710801204227899, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # leg 5: U (1) at a_5
  - {j: 40, ant: 39, mu: 0, alpha: pi/2, d: 0, theta: q40 + 1.3232995977560227, inertia: {XX: 0.167466666667, XY: 0, XZ: 0, YY: 0.0016, YZ: 0, ZZ: 0.167466666667, MX: 0, MY: 0.5, MZ: 0, M: 2, IA: 0, FS: 0, FV: 0}}  # U (2), cylinder
  - {j: 41, ant: 40, sigma: 1, mu: 1, alpha: -pi/2, d: 0, r: q41 + 0.8397695293129669, limits: [-0.25, 0.25], inertia: {XX: 0.083489583333, XY: 0, XZ: 0, YY: 0.083489583333, YZ: 0, ZZ: 0.0003125, MX: 0, MY: 0, MZ: -0.25, M: 1, IA: 0, FS: 0, FV: 0}}  # prismatic (actuated), rod
  - {j: 42, ant: 41, mu: 0, alpha: 0, d: 0, theta: q42 + 2.2857480988400427, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (1)
  - {j: 43, ant: 42, mu: 0, alpha: pi/2, d: 0, theta: q43 + 1.7327502385979534, inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, FV: 0}}  # ball joint (2)
  - {j: 44, ant: 18, alpha: -pi/2, d: 0, theta: q44, closes: 8}  # cut: leg 0 on K_0
  - {j: 45, ant: 23, alpha: -pi/2, d: 0, theta: q45, closes: 9}  # cut: leg 1 on K_1
  - {j: 46, ant: 28, alpha: -pi/2, d: 0, theta: q46, closes: 10}  # cut: leg 2 on K_2
  - {j: 47, ant: 33, alpha: -pi/2, d: 0, theta: q47, closes: 11}  # cut: leg 3 on K_3
  - {j: 48, ant: 38, alpha: -pi/2, d: 0, theta: q48, closes: 12}  # cut: leg 4 on K_4
  - {j: 49, ant: 43, alpha: -pi/2, d: 0, theta: q49, closes: 13}  # cut: leg 5 on K_5
