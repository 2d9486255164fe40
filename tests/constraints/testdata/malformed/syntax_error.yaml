format: tangent/constraints
version: 1
frame: base
margin: [0.1, 0.2
boxes: []
