# expect: 4:18: yaml: expected ',' or '}', but got ':'
name: broken
frames:
  - {alpha: pi/2 : 3}
