# expect: 3:1: frame: unknown key (did you mean 'frames'?)
name: r
frame:
  - {alpha: 0}
