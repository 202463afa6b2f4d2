# expect: 4:16: alpha: duplicate key (first given on line 4)
name: r
frames:
  - {alpha: 0, alpha: pi}
