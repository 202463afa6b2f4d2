# expect: 4:14: parameters[0]: 'D3' is declared twice (first on line 3)
name: r
constants: {D3: 0.4}
parameters: [D3]
frames:
  - {d: D3}
