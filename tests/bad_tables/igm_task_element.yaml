# expect: 6:18: igm.task[1]: unknown pose element 'Rz' (expected one of sx, sy, sz, nx, ny, nz, ax, ay, az, Px, Py, Pz)
name: r
frames:
  - {j: 1}
  - {j: 2, alpha: pi/2}
igm: {task: [Px, Rz]}
