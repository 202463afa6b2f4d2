# expect: 3:13: constants.q1: 'q1' is a reserved name (joint variables, S/C, inertial parameters and G1..G3 are named by symgen)
name: r
constants: {q1: 0.4}
frames:
  - {alpha: 0}
