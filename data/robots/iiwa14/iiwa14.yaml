format: tangent/robot
version: 1
name: iiwa14
urdf: iiwa14.urdf
packages: {}
base_link: base
tip_link: iiwa_link_ee
spheres: iiwa14_spheres.yaml
scene_links: [iiwa_link_2, iiwa_link_3, iiwa_link_4, iiwa_link_5, iiwa_link_6, iiwa_link_7]
