# expect: 5:15: frames[1].inertia.MASS: unknown key
name: r
frames:
  - alpha: 0
    inertia: {MASS: 3.0}
