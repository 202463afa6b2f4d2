# expect: 5:4: E: rotation part is not orthonormal with determinant +1
name: r
frames:
  - {alpha: 0}
E: [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
