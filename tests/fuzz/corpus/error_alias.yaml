blockwork: 1
name: &n bomb
blocks:
  - &b {name: a, type: constant, parameters: {value: [1, 2, 3]}}
  - *b
