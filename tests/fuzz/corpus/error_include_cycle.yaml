blockwork: 1
name: c
blocks:
  - {name: x, include: cycle.yaml}
  - {name: missing, include: no_such_file.yaml}
