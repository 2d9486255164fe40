format: tangent/constraints
version: 1
margin: 0.02
