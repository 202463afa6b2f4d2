# expect: 4:9: frames[1].d: expected a number or an expression, got a boolean
name: r
frames:
  - {d: yes}
