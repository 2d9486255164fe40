# the sphere's radius is NaN: must be reported at its line and key
format: tangent/render
version: 1
table: {height: 0.0, center: [0.5, 0.0], size: [0.6, 0.6]}
cameras:
  - {name: cam, width: 96, height: 72, K: [80, 0, 48, 0, 80, 36, 0, 0, 1], depth_scale: 0.001,
     look_at: {eye: [0.5, -0.6, 0.5], target: [0.5, 0.0, 0.0]}}
objects:
  - id: 1
    shape: sphere
    radius: .nan
    pose: {x: 0.45, y: 0.0}
