# expect: 5:11: frames[2].ant: antecedent must satisfy 0 <= ant < j = 2, got 2
name: r
frames:
  - {ant: 0}
  - {ant: 2}
