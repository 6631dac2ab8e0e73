blockwork: 1
name: linear
blocks:
  - {name: s, type: sine, parameters: {amplitude: 1, frequency: 2, phase: 0.1, bias: 0, size: 2}}
  - {name: r, type: ramp, parameters: {slope: 0.5, start_time: 0.2}}
  - {name: p, type: pulse_generator, parameters: {amplitude: 1, period: 0.5, pulse_width: 0.3}}
  - {name: m, type: mux, parameters: {input_sizes: [2, 1, 1]}}
  - {name: K, type: matrix_gain, parameters: {matrix: {rows: 2, cols: 4, data: [1, 0, 0.5, 0, 0, 1, 0, -0.5]}}}
  - name: ss
    type: linear_system
    parameters:
      A: {rows: 2, cols: 2, data: [0, 1, -4, -0.4]}
      B: {rows: 2, cols: 2, data: [0, 0, 1, 0.5]}
      C: {rows: 1, cols: 2, data: [1, 0]}
      D: {rows: 1, cols: 2, data: [0, 0]}
      x0: [0.1, 0]
  - {name: tf, type: transfer_function, parameters: {num: [1], den: [1, 2, 1]}}
  - {name: pid, type: pid_controller, parameters: {kp: 2, ki: 1, kd: 0.1, filter_coefficient: 50, lower: -3, upper: 3, kb: 1}}
  - {name: d, type: demux, parameters: {output_sizes: [1, 1]}}
  - {name: prod, type: product, parameters: {size: 1}}
  - {name: lut, type: lookup_table_1d, parameters: {breakpoints: [-1, 0, 1], values: [0, 0.5, 2], out_of_range: extrapolate}}
  - name: lut2
    type: lookup_table_2d
    parameters:
      breakpoints0: [0, 1]
      breakpoints1: [0, 1, 2]
      table: {rows: 2, cols: 3, data: [0, 1, 2, 1, 2, 3]}
  - {name: tr, type: trajectory_source, parameters: {knots: [0, 1, 2], values: {rows: 1, cols: 3, data: [0, 1, 0]}, interpolation: cubic, end_condition: natural}}
  - {name: clk, type: clock}
  - {name: noise, type: gaussian_noise, parameters: {std: 0.1, period: 0.01, seed: 7}}
  - {name: sum, type: adder, parameters: {num_inputs: 3, size: 1}}
connections:
  - "s.y -> m.u0"
  - "r.y -> m.u1"
  - "p.y -> m.u2"
  - "m.y -> K.u"
  - "K.y -> ss.u"
  - "ss.y -> tf.u"
  - "tf.y -> pid.e"
  - "K.y -> d.u"
  - "d.y0 -> prod.u0"
  - "d.y1 -> prod.u1"
  - "prod.y -> lut.u"
  - "lut.y -> lut2.u0"
  - "clk.y -> lut2.u1"
  - "lut2.y -> sum.u0"
  - "tr.y -> sum.u1"
  - "noise.y -> sum.u2"
outputs:
  - {name: u, from: pid.y}
  - {name: total, from: sum.y}
simulation:
  integrator: erk
  t_final: 2
