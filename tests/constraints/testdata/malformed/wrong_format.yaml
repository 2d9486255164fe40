format: tangent/spheres
version: 1
frame: base
