# expect: 5:16: frames[2].aplha: unknown key (did you mean 'alpha'?)
name: r
frames:
  - {alpha: 0}
  - {alpha: 0, aplha: pi/2}
