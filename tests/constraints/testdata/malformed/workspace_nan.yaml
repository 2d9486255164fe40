format: tangent/constraints
version: 1
frame: base
workspace: {min: [0, .nan, 0], max: [1, 1, 1]}
