# expect: 5:5: frames[2]: expected a mapping, got str 'revolute'
name: r
frames:
  - {alpha: 0}
  - revolute
