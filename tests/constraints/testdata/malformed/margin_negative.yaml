format: tangent/constraints
version: 1
frame: base
margin: -0.01
