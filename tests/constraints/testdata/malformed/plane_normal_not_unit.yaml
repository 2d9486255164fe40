format: tangent/constraints
version: 1
frame: base
planes:
  - {name: table, normal: [0, 0, 2], offset: 0}
