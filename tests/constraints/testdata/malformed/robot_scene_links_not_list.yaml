format: tangent/robot
version: 1
name: fr3
urdf: fr3.urdf
base_link: base
tip_link: tcp
scene_links: fr3_link2
