blockwork: 1
base: base.yaml
remove: [plant, nothing]
disconnect: ["src.y -> plant.u", ".u -> inner/x.u"]
unexport_inputs: [inner.u]
add:
  - {name: inner/x, type: gain}
  - {name: deep/nested/block, type: gain}
connect: ["a/b.y -> c/d.u"]
repoint_outputs:
  .none: inner/x.y
set:
  inner/x.initial_value[3]: 1
