# Transparent and dark objects: a table with six objects, two of them glass (a jar and a clear box,
# whose depth passes through to whatever is behind them, with sparse returns on their rims) and one
# black box (no depth at all), seen by four RGB-D cameras at 848x480 (RealSense D435-like
# intrinsics) from the left, the right, the far side (plumb-bob distortion) and over the robot
# base, ~0.8-1.2 m away, with the noise model of tabletop_3cam. The masks still hold every object.
# Render: tangent render data/scenes/tabletop_glass_4cam.render.yaml -o data/scenes/tabletop_glass_4cam --force
format: tangent/render
version: 1
seed: 20261214
frames: 1
light: [0.3, 0.4, 1.0]          # towards the light, base frame
table:
  height: 0.0                   # top face z (m)
  center: [0.58, 0.0]
  size: [0.9, 1.0]              # along base x, y (m)
  thickness: 0.04
  colour: [168, 128, 88]
  checker: 0.1                  # RGB only
floor: {height: -0.75, colour: [90, 90, 95]}
cameras:
  - name: left
    width: 848
    height: 480
    K: [612, 0, 424, 0, 612, 240, 0, 0, 1]
    depth_scale: 0.001
    look_at: {eye: [0.52, 0.92, 0.55], target: [0.58, 0.0, 0.05], up: [0, 0, 1]}
  - name: right
    width: 848
    height: 480
    K: [608, 0, 421, 0, 608, 242, 0, 0, 1]
    depth_scale: 0.001
    look_at: {eye: [0.64, -0.88, 0.68], target: [0.58, 0.0, 0.05], up: [0, 0, 1]}
  - name: far_top
    width: 848
    height: 480
    K: [616, 0, 426, 0, 616, 238, 0, 0, 1]
    distortion: {model: plumb_bob, coeffs: [0.04, -0.08, 0.0004, -0.0003, 0.02]}
    depth_scale: 0.001
    look_at: {eye: [1.42, 0.10, 0.85], target: [0.58, 0.0, 0.0], up: [0, 0, 1]}
  - name: base_low
    width: 848
    height: 480
    K: [604, 0, 425, 0, 604, 239, 0, 0, 1]
    depth_scale: 0.001
    look_at: {eye: [-0.30, -0.12, 0.45], target: [0.58, 0.0, 0.04], up: [0, 0, 1]}
objects:
  - {id: 1, name: jar, shape: cylinder, radius: 0.04, height: 0.15, pose: {x: 0.73, y: -0.29},
     colour: [190, 220, 230], material: {type: transparent, rim: {cos_max: 0.3, probability: 0.3}, tint: 0.3}}
  - {id: 2, name: glass_box, shape: box, size: [0.12, 0.08, 0.10], pose: {x: 0.64, y: 0.03, yaw_deg: 20},
     colour: [200, 230, 215], material: {type: transparent, rim: {cos_max: 0.3, probability: 0.3}, tint: 0.3}}
  - {id: 3, name: black_box, shape: box, size: [0.10, 0.08, 0.12], pose: {x: 0.38, y: 0.07, yaw_deg: -15},
     colour: [22, 22, 26], material: dark}
  - {id: 4, name: mug, role: target, shape: mesh, mesh: meshes/mug.obj, scale: 1.0,
     pose: {x: 0.58, y: -0.19, yaw_deg: 150}, colour: [240, 240, 240]}
  - {id: 5, name: tea_box, margin: 0.01, shape: box, size: [0.14, 0.06, 0.18], pose: {x: 0.76, y: 0.28, yaw_deg: 35},
     colour: [40, 110, 210]}
  - {id: 6, name: can, shape: cylinder, radius: 0.033, height: 0.12, pose: {x: 0.44, y: 0.31}, colour: [50, 170, 70]}
noise:
  depth_sigma: {a: 0.0008, b: 0.0025}   # sigma(z) = a + b z^2 (m): 3.3 mm at 1 m, 6.4 mm at 1.5 m
  dropout: 0.01
  edges: {threshold: 0.02, width_px: 2, flying_probability: 0.4, dropout: 0.25}
  extrinsic_error: {translation_mm: 1.0, rotation_deg: 0.1}
  depth_range: [0.25, 4.0]
