# Includes itself: reading it is an include cycle.
blockwork: 1
name: cycle
blocks:
  - {name: again, include: cycle.yaml}
