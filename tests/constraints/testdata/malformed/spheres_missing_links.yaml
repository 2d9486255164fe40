format: tangent/spheres
version: 1
robot: fr3
