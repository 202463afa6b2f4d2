# Slider-crank (an in-line press or pump drive): the crank (joint 1, 0.05 m) is driven, the
# connecting rod (link 2, 0.2 m) and the slider (prismatic joint 3, along x0) follow. The
# loop is cut at the rod-slider pin: frame 4 is fixed on the slider at the pin, and the cut
# frame 5, carried by the rod, closes on it. Frame 3 puts the slider's axis z3 along x0
# (gamma = alpha = pi/2); at q = 0 crank and rod lie along x0 and the slider is 0.25 m out.
# A prismatic passive joint: the loop has no closed form here, symgen generates the
# iterative solution.
name: slidercrank
title: Slider-crank (in-line)
source: Khalil & Dombre, closed chains (equivalent tree and cut joint)
gravity: [0, -9.81, 0]
frames:
  - {j: 1, ant: 0, sigma: 0, mu: 1, alpha: 0, d: 0, theta: q1}
  - {j: 2, ant: 1, sigma: 0, mu: 0, alpha: 0, d: 0.05, theta: q2}
  - {j: 3, ant: 0, sigma: 1, mu: 0, gamma: pi/2, alpha: pi/2, theta: 0, r: q3 + 0.25}
  - {j: 4, ant: 3, sigma: 2, alpha: -pi/2, d: 0, theta: 0,
     inertia: {XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0}}
  - {j: 5, ant: 2, sigma: 0, alpha: 0, d: 0.2, theta: q5, closes: 4}
