format: tangent/spheres
version: 1
robot: fr3
links:
  - link: a
    spheres: []
  - link: a
    spheres: []
