blockwork: 1
base: base.yaml
name: variant
remove: [sat]
disconnect: []
add:
  - {name: gain, type: gain, parameters: {k: -1}}
  - {name: inner/k, type: gain, parameters: {k: 0.5}}
connect:
  - "plant.y -> gain.u"
  - "gain.y -> inner.u"
  - "gain.y -> inner.v"
unexport_outputs: [.y]
export_outputs:
  - {name: .y2, from: gain.y}
  - {name: inner.k_y, from: inner/k.y}
export_inputs:
  - {name: inner.v, to: [inner/k.u]}
repoint_outputs:
  inner.y: inner/k.y
set:
  plant/lag.tau: 0.2
  src.final_value: 2
simulation:
  integrator: esdirk
  t_final: 2
