format: tangent/constraints
version: 2
frame: base
