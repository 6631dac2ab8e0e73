blockwork: 2
name: bad
blocks:
  - {name: a, type: gian, parameters: {k: 1}}
  - {name: b, type: gain, parameters: {kk: 1, k: "2"}}
  - {name: a, type: gain}
  - {name: "x.y", diagram: {blocks: []}, parameters: {}}
connections:
  - "a.y -> b.u -> c.u"
  - "a -> b.u"
simulation: {integrator: euler, rtol: nan, max_steps: 1.5, linear_solver: lu, check_finite: maybe}
log: {period: -1, ports: [a]}
metrics:
  - {name: m, kind: mean, of: a.y, window: [2, 1], components: all}
