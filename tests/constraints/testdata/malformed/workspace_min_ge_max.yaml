format: tangent/constraints
version: 1
frame: base
workspace:
  min: [0, 0.5, 0]
  max: [1, 0.5, 1]
