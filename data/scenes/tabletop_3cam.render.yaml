# The bundled default scene: a table in front of the robot (base frame at the robot base, table top
# at z = 0), seven objects standing on it, three RGB-D cameras at 1280x720 from the left, the right
# and the front-top, ~1.0-1.2 m away, with a RealSense-like noise model.
# Render: tangent render data/scenes/tabletop_3cam.render.yaml -o data/scenes/tabletop_3cam --force
format: tangent/render
version: 1
seed: 20261212
frames: 1
light: [0.3, 0.4, 1.0]          # towards the light, base frame
table:
  height: 0.0                   # top face z (m)
  center: [0.55, 0.0]
  size: [1.0, 1.2]              # along base x, y (m)
  thickness: 0.04
  colour: [168, 128, 88]
  checker: 0.1                  # RGB only
floor: {height: -0.75, colour: [90, 90, 95]}
cameras:
  - name: left
    width: 1280
    height: 720
    K: [910, 0, 640, 0, 910, 360, 0, 0, 1]
    depth_scale: 0.001
    look_at: {eye: [0.50, 0.85, 0.60], target: [0.58, 0.0, 0.04], up: [0, 0, 1]}
  - name: right
    width: 1280
    height: 720
    K: [905, 0, 636, 0, 905, 362, 0, 0, 1]
    depth_scale: 0.001
    look_at: {eye: [0.45, -0.90, 0.55], target: [0.58, 0.0, 0.04], up: [0, 0, 1]}
  - name: front_top
    width: 1280
    height: 720
    K: [915, 0, 642, 0, 915, 358, 0, 0, 1]
    distortion: {model: plumb_bob, coeffs: [0.04, -0.08, 0.0004, -0.0003, 0.02]}
    depth_scale: 0.001
    look_at: {eye: [1.40, 0.10, 0.85], target: [0.56, 0.0, 0.0], up: [0, 0, 1]}
objects:
  - {id: 1, name: apple, role: target, shape: sphere, radius: 0.04, pose: {x: 0.52, y: 0.02}, colour: [210, 35, 35]}
  - {id: 2, name: cereal_box, role: obstacle, margin: 0.01, shape: box, size: [0.20, 0.07, 0.26],
     pose: {x: 0.70, y: -0.22, yaw_deg: 25}, colour: [235, 185, 35]}
  - {id: 3, name: tea_box, shape: box, size: [0.08, 0.06, 0.10], pose: {x: 0.38, y: 0.27, yaw_deg: -40},
     colour: [40, 110, 210]}
  - {id: 4, name: can, shape: cylinder, radius: 0.033, height: 0.12, pose: {x: 0.76, y: 0.16}, colour: [50, 170, 70]}
  - {id: 5, name: book, shape: box, size: [0.22, 0.15, 0.03], pose: {x: 0.36, y: -0.20, yaw_deg: 10},
     colour: [150, 60, 190]}
  - {id: 6, name: mug, shape: mesh, mesh: meshes/mug.obj, scale: 1.0, pose: {x: 0.56, y: 0.30, yaw_deg: 120},
     colour: [240, 240, 240]}
  - {id: 7, name: bottle, shape: cylinder, radius: 0.035, height: 0.24, pose: {x: 0.88, y: -0.02},
     colour: [30, 180, 180]}
noise:
  depth_sigma: {a: 0.0008, b: 0.0025}   # sigma(z) = a + b z^2 (m): 3.3 mm at 1 m, 6.4 mm at 1.5 m
  dropout: 0.01
  edges: {threshold: 0.02, width_px: 2, flying_probability: 0.4, dropout: 0.25}
  extrinsic_error: {translation_mm: 1.0, rotation_deg: 0.1}
  depth_range: [0.25, 4.0]
