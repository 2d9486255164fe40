format: tangent/constraints
version: 1
frame: base
created: "2026-12-12T22:00:00Z"
source: {scene: data/samples/scene, tool: "tangent 0.1.0"}
margin: 0.02
workspace: {min: [-0.2, -0.6, 0.0], max: [0.9, 0.6, 1.2]}
planes:
  - {name: table, normal: [0, 0, 1], offset: 0.0}
boxes:
  - name: mug
    id: 2
    center: [0.45, 0.12, 0.05]
    rotation: [[0.8660254037844387, -0.5, 0], [0.5, 0.8660254037844387, 0], [0, 0, 1]]
    size: [0.09, 0.09, 0.1]
    velocity: [0, 0, 0]
    angular_velocity: [0, 0, 0]
    points: 1834
    views: 3
    source: {method: points, views: [left, right, top], valid_depth_share: 0.94, consistent_depth_share: 0.9}
  - name: cereal_box
    id: 4
    center: [0.55, -0.2, 0.15]
    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    size: [0.2, 0.07, 0.3]
    points: 5210
    views: 2
    source:
      method: points+silhouette
      views: [right, top]
      valid_depth_share: 0.88
      consistent_depth_share: 0.71
      conservative: false
