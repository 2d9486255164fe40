format: tangent/spheres
version: 1
robot: fr3
links:
  - link: fr3_link1
    spheres:
      - {center: [0, 0, 0], radius: 0.05}
      - {center: [0, 0, 0.1], radius: 0}
