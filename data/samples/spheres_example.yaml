# format example only: these spheres are illustrative, not a verified cover of any mesh
format: tangent/spheres
version: 1
robot: fr3
source: {urdf: ../robots/fr3/fr3.urdf, meshes: collision, tolerance: 0.001}
links:
  - link: fr3_link1
    spheres:
      - {center: [0, 0, -0.15], radius: 0.08}
      - {center: [0, 0, -0.05], radius: 0.075}
  - link: fr3_hand
    spheres:
      - {center: [0, 0.05, 0.03], radius: 0.045}
      - {center: [0, -0.05, 0.03], radius: 0.045}
