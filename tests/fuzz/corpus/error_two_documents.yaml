blockwork: 1
name: one
blocks: []
---
blockwork: 1
name: two
blocks: []
