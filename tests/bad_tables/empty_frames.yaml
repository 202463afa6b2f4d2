# expect: 3:9: frames: expected a non-empty list, one entry per frame
name: r
frames: []
