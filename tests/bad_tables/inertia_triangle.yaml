# expect: 5:14: frames[1].inertia: inertia about the centre of mass violates the triangle inequality: principal moments 0.01, 0.02, 0.5 (kg m^2), the largest exceeds the sum of the other two
name: r
frames:
  - alpha: 0
    inertia: {XX: 0.01, XY: 0, XZ: 0, YY: 0.02, YZ: 0, ZZ: 0.5, MX: 0, MY: 0, MZ: 0, M: 1.0}
