# expect: 5:9: frames[2].j: frames must be listed in order: entry 2 says j = 3
name: r
frames:
  - {j: 1}
  - {j: 3}
