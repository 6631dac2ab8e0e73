blockwork: 1
name: lag_loop
blocks:
  - name: source
    type: constant
    parameters: {value: 2}
  - name: plant
    diagram:
      blocks:
        - {name: sum, type: adder, parameters: {signs: "+-", size: 1}}
        - {name: x, type: integrator, parameters: {initial_value: 0.5}}
        - {name: a, type: gain, parameters: {k: 3}}
      connections:
        - "sum.y -> x.u"
        - "x.y -> a.u"
        - "a.y -> sum.u1"
      inputs:
        - {name: u, to: sum.u0}
      outputs:
        - {name: y, from: x.y}
connections:
  - "source.y -> plant.u"
outputs:
  - {name: y, from: plant.y}
simulation:
  integrator: bdf
  rtol: 1e-10
  atol: 1e-12
  t_final: 1.5
log:
  period: 0.25
  ports: [plant.y, plant/a.y]
metrics:
  - {name: final_x, kind: final, of: plant.y}
  - {name: peak_a, kind: max_abs, of: "plant/a.y[0]", window: [0.5, 1.5], components: each}
