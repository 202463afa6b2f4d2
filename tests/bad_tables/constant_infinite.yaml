# expect: 4:7: constants.L1: inf is not a finite number (too large for a double, or not a number)
name: r
constants:
  L1: 1e400
frames:
  - {d: L1}
