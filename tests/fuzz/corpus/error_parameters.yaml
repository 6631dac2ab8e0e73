blockwork: 1
name: params
blocks:
  - {name: K, type: matrix_gain, parameters: {matrix: {rows: 2, cols: 2, data: [1, 2, 3]}}}
  - {name: big, type: gain, parameters: {k: 1, size: 1048577}}
  - {name: tf, type: transfer_function, parameters: {num: [1, 2, 3], den: [0, 1]}}
  - {name: lut, type: lookup_table_1d, parameters: {breakpoints: [1, 0], values: [0, 1]}}
  - {name: m, type: mux, parameters: {input_sizes: [1048576, 1048576]}}
  - {name: d, type: discrete_time_delay, parameters: {period: 0, delay_steps: 1e9}}
set:
  K.matrix[2][0]: 1
  tf.num[7]: 1
  big.size[0]: 2
  nowhere/x.k: 1
