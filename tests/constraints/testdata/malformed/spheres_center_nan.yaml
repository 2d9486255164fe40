format: tangent/spheres
version: 1
robot: fr3
links:
  - link: a
    spheres:
      - {center: [0, .NaN, 0], radius: 0.1}
