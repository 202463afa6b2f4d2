# expect: 5:14: frames[1].inertia: inertia about the centre of mass is not positive semidefinite: principal moments -0.15, -0.15, 0.1 (kg m^2); the table gives it about O_j, with the first moments MS = M S_j
name: r
frames:
  - alpha: 0
    inertia: {XX: 0.1, XY: 0, XZ: 0, YY: 0.1, YZ: 0, ZZ: 0.1, MX: 0.5, MY: 0, MZ: 0, M: 1.0}
