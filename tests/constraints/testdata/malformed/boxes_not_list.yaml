format: tangent/constraints
version: 1
frame: base
boxes: {name: b}
