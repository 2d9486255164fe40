format: tangent/robot
version: 1
name: fr3
base_link: base
tip_link: tcp
