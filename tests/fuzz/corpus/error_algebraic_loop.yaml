blockwork: 1
name: loop
blocks:
  - {name: a, type: gain, parameters: {k: 2}}
  - name: inner
    diagram:
      blocks:
        - {name: b, type: gain, parameters: {k: 0.5}}
      inputs: [{name: u, to: b.u}]
      outputs: [{name: y, from: b.y}]
connections:
  - "a.y -> inner.u"
  - "inner.y -> a.u"
