# expect: 6:22: frames[2].d: unknown symbol 'D4'
name: r
constants: {D3: 0.4}
frames:
  - {alpha: 0}
  - {alpha: pi/2, d: D4}
