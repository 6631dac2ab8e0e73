# A sub-diagram the fuzz inputs can include ("include: sub.yaml"): y = lag(k u).
blockwork: 1
name: sub
blocks:
  - {name: k, type: gain, parameters: {k: 2, size: 1}}
  - {name: lag, type: first_order_lag, parameters: {tau: 0.5, size: 1}}
connections:
  - "k.y -> lag.u"
inputs:
  - {name: u, to: k.u}
outputs:
  - {name: y, from: lag.y}
