# expect: 4:13: frames[1].alpha: bad expression 'pi/*2': invalid syntax
name: r
frames:
  - {alpha: pi/*2}
