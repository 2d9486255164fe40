format: tangent/constraints
version: one
frame: base
