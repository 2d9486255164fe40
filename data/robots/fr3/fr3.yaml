format: tangent/robot
version: 1
name: fr3
urdf: fr3.urdf
packages: {}
base_link: base
tip_link: fr3_hand_tcp
spheres: fr3_spheres.yaml
scene_links: [fr3_link2, fr3_link3, fr3_link4, fr3_link5, fr3_link6, fr3_link7, fr3_hand]
held_joints: {fr3_finger_joint1: 0.04, fr3_finger_joint2: 0.04}
