# a tiny scene for the CLI test: one 96x72 camera, a ball and a box on a table
format: tangent/render
version: 1
seed: 3
frames: ["000001"]
table: {height: 0.0, center: [0.5, 0.0], size: [0.6, 0.6]}
cameras:
  - {name: cam, width: 96, height: 72, K: [80, 0, 48, 0, 80, 36, 0, 0, 1], depth_scale: 0.001,
     look_at: {eye: [0.5, -0.6, 0.5], target: [0.5, 0.0, 0.0]}}
objects:
  - {id: 1, name: ball, role: target, shape: sphere, radius: 0.05, pose: {x: 0.45, y: 0.0}}
  - {id: 2, name: crate, shape: box, size: [0.1, 0.1, 0.08], pose: {x: 0.6, y: 0.05, yaw: 0.3}}
noise:
  depth_sigma: {a: 0.001, b: 0.002}
  dropout: 0.01
