# A base the fuzz inputs can vary ("base: base.yaml"): a step through an
# included lag into a saturation and a nested integrator, logged, with metrics.
blockwork: 1
name: base
blocks:
  - {name: src, type: step, parameters: {step_time: 0.1, final_value: 1}}
  - {name: plant, include: sub.yaml}
  - {name: sat, type: saturation, parameters: {lower: -0.5, upper: 0.5}}
  - name: inner
    diagram:
      blocks:
        - {name: x, type: integrator, parameters: {initial_value: 0}}
      inputs:
        - {name: u, to: x.u}
      outputs:
        - {name: y, from: x.y}
connections:
  - "src.y -> plant.u"
  - "plant.y -> sat.u"
  - "sat.y -> inner.u"
outputs:
  - {name: y, from: inner.y}
simulation:
  integrator: bdf
  rtol: 1e-8
  t_final: 1
log:
  period: 0.1
  ports: [plant.y, inner/x.y]
metrics:
  - {name: peak, kind: max_abs, of: inner/x.y}
