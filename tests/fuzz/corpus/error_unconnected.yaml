blockwork: 1
name: open
blocks:
  - {name: s, type: adder, parameters: {signs: "+-", size: 2}}
  - {name: c, type: constant, parameters: {value: 1}}
connections:
  - "c.y -> s.u0"
  - "c.y -> s.u9"
inputs:
  - {to: [s.u1, s.u1]}
outputs:
  - {name: y, from: s.nothing}
log: {period: 0.1, ports: [s.y, nope/s.y, s.y]}
