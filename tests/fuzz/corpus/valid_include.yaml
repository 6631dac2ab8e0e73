blockwork: 1
name: two_lags
blocks:
  - {name: c, type: constant, parameters: {value: 1}}
  - {name: first, include: sub.yaml}
  - {name: second, include: ./sub.yaml}
connections:
  - "c.y -> first.u"
  - "first.y -> second.u"
set:
  first/k.k: 3
  second/lag.tau: 0.25
log:
  period: 0.1
  ports: [second.y, first/lag.y]
