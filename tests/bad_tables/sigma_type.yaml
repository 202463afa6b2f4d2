# expect: 4:13: frames[1].sigma: expected an integer, got str 'revolute'
name: r
frames:
  - {sigma: revolute}
