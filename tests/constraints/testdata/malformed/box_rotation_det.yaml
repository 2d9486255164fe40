format: tangent/constraints
version: 1
frame: base
boxes:
  - name: b
    center: [0.5, 0, 0.1]
    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]
    size: [0.1, 0.1, 0.1]
