# A moving scene: the table in front of the FR3 (base frame at the robot base, table top at z = 0)
# as in tabletop_small, a box sliding across it towards the robot at 0.3 m/s, an apple and a can
# standing still beside its path; two RGB-D cameras at 424x240 (a RealSense D435's small mode).
# 18 frames at 15 Hz (1.13 s) keep the rendered folder under 4 MB: a noisy 424x240 depth image is
# ~90 kB, so 30 Hz for 2 s (60 frames) would be 12 MB.
# Render: tangent render data/scenes/moving_box.render.yaml -o data/scenes/moving_box --force
format: tangent/render
version: 1
seed: 20261221
frames: 18                      # t = 0 .. 1.133 s
frame_rate: 15
table: {height: 0.0, center: [0.55, 0.0], size: [0.8, 0.9], thickness: 0.04, checker: 0.1}
floor: {height: -0.75}
cameras:
  - name: left
    width: 424
    height: 240
    K: [305, 0, 212, 0, 305, 120, 0, 0, 1]
    depth_scale: 0.001
    look_at: {eye: [0.50, 0.80, 0.60], target: [0.55, 0.0, 0.04]}
  - name: right
    width: 424
    height: 240
    K: [305, 0, 212, 0, 305, 120, 0, 0, 1]
    distortion: {model: plumb_bob, coeffs: [0.03, -0.05, 0.0, 0.0, 0.0]}
    depth_scale: 0.001
    look_at: {eye: [0.55, -0.85, 0.65], target: [0.55, 0.0, 0.04]}
objects:
  # from x = 0.85 to 0.51 (the table's near edge is at x = 0.15): 0.3 m/s towards the base
  - {id: 1, name: box, role: obstacle, margin: 0.01, shape: box, size: [0.12, 0.08, 0.08],
     pose: {x: 0.85, y: 0.05}, colour: [40, 110, 210], motion: {velocity: [-0.3, 0.0, 0.0]}}
  - {id: 2, name: apple, role: target, shape: sphere, radius: 0.04, pose: {x: 0.50, y: -0.20}, colour: [210, 35, 35]}
  - {id: 3, name: can, shape: cylinder, radius: 0.033, height: 0.12, pose: {x: 0.70, y: 0.25}, colour: [50, 170, 70]}
noise:
  depth_sigma: {a: 0.0008, b: 0.0025}
  dropout: 0.01
  edges: {threshold: 0.02, width_px: 1, flying_probability: 0.4, dropout: 0.25}
  extrinsic_error: {translation_mm: 2.0, rotation_deg: 0.2}
  depth_range: [0.25, 4.0]
