blockwork: 1
name: nonlinear
blocks:
  - {name: s, type: sine, parameters: {amplitude: 2, frequency: 3}}
  - {name: sat, type: saturation, parameters: {lower: -1, upper: .inf}}
  - {name: dz, type: dead_zone, parameters: {lower: -0.2, upper: 0.2}}
  - {name: rl, type: rate_limiter, parameters: {rising_rate: 1, falling_rate: 2, tau: 0.01}}
  - {name: relay, type: relay, parameters: {switch_on_point: 0.5, switch_off_point: -0.5, on_value: 1, off_value: -1}}
  - {name: q, type: quantizer, parameters: {interval: 0.25}}
  - {name: bl, type: backlash, parameters: {width: 0.1}}
  - {name: sw, type: switch, parameters: {criterion: "u2 >= threshold", threshold: 0, size: 1}}
  - {name: mm, type: min_max, parameters: {function: max, num_inputs: 2, size: 1}}
  - {name: a, type: abs, parameters: {zero_crossings: 0, size: 1}}
  - {name: sg, type: sign, parameters: {size: 1}}
  - {name: w, type: wrap_to_range, parameters: {low: -3.14159, high: 3.14159}}
  - {name: lag, type: first_order_lag, parameters: {tau: 0.1, start_at_rest: 1}}
connections:
  - "s.y -> sat.u"
  - "sat.y -> dz.u"
  - "dz.y -> rl.u"
  - "rl.y -> relay.u"
  - "relay.y -> q.u"
  - "q.y -> bl.u"
  - "bl.y -> sw.u0"
  - "s.y -> sw.control"
  - "dz.y -> sw.u1"
  - "sw.y -> mm.u0"
  - "s.y -> mm.u1"
  - "mm.y -> a.u"
  - "a.y -> sg.u"
  - "sg.y -> w.u"
  - "w.y -> lag.u"
simulation:
  integrator: bdf
  check_crossing_direction: true
  t_final: 1
log:
  period: 0.01
  ports: [lag.y, relay.y]
metrics:
  - {name: gap, kind: rms, of: lag.y, minus: relay.y}
