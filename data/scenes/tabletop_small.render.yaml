# A small, fast scene for tests: two cameras at 640x480, four objects on the table.
# Render: tangent render data/scenes/tabletop_small.render.yaml -o data/scenes/tabletop_small --force
format: tangent/render
version: 1
seed: 7
frames: 1
table: {height: 0.0, center: [0.55, 0.0], size: [0.8, 0.9], thickness: 0.04, checker: 0.1}
floor: {height: -0.75}
cameras:
  - name: left
    width: 640
    height: 480
    K: [600, 0, 320, 0, 600, 240, 0, 0, 1]
    depth_scale: 0.001
    look_at: {eye: [0.45, 0.75, 0.55], target: [0.56, 0.0, 0.04]}
  - name: right
    width: 640
    height: 480
    K: [600, 0, 320, 0, 600, 240, 0, 0, 1]
    distortion: {model: plumb_bob, coeffs: [0.03, -0.05, 0.0, 0.0, 0.0]}
    depth_scale: 0.001
    look_at: {eye: [0.50, -0.80, 0.60], target: [0.56, 0.0, 0.04]}
objects:
  - {id: 1, name: apple, role: target, shape: sphere, radius: 0.04, pose: {x: 0.50, y: 0.05}}
  - {id: 2, name: box, margin: 0.01, shape: box, size: [0.16, 0.10, 0.12], pose: {x: 0.68, y: -0.12, yaw_deg: 30}}
  - {id: 3, name: can, shape: cylinder, radius: 0.033, height: 0.12, pose: {x: 0.66, y: 0.18}}
  - {id: 4, name: mug, shape: mesh, mesh: meshes/mug.obj, pose: {x: 0.40, y: -0.15, yaw_deg: 200}}
noise:
  depth_sigma: {a: 0.0008, b: 0.0025}
  dropout: 0.01
  edges: {threshold: 0.02, width_px: 1, flying_probability: 0.4, dropout: 0.25}
  extrinsic_error: {translation_mm: 2.0, rotation_deg: 0.2}
  depth_range: [0.25, 4.0]
