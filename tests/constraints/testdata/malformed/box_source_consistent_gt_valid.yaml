format: tangent/constraints
version: 1
frame: base
boxes:
  - name: glass_jar
    id: 7
    center: [0.5, -0.1, 0.06]
    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    size: [0.08, 0.08, 0.12]
    points: 0
    views: 1
    source:
      method: hull
      views: [top]
      valid_depth_share: 0.04
      consistent_depth_share: 0.3
      conservative: true
