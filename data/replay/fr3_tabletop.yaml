# A hand-written constraint set for the FR3 replay example: table, workspace and a crate.
format: tangent/constraints
version: 1
frame: base
margin: 0.02
workspace: {min: [-0.6, -0.9, -0.2], max: [1.1, 0.9, 1.4]}
planes:
  - {name: table, normal: [0, 0, 1], offset: 0.0}
boxes:
  - name: crate
    center: [0.55, 0.25, 0.1]
    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    size: [0.2, 0.2, 0.2]
