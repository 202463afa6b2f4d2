# expect: 3:17: constants.D3: expected a number, got str 'long'
name: r
constants: {D3: long}
frames:
  - {d: D3}
