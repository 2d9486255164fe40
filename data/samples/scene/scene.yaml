format: tangent/scene
version: 1
frame: base
cameras:
  - name: left
    width: 1280
    height: 720
    K: [910.0, 0, 640.0, 0, 910.0, 360.0, 0, 0, 1]
    distortion: {model: plumb_bob, coeffs: [0.01, -0.02, 0.0, 0.0, 0.0]}
    depth_scale: 0.001
    # looking down at the table from the left, 1.2 m up
    T_base_camera: [[0, -0.7071067811865476, 0.7071067811865476, -0.3], [-1, 0, 0, 0.6], [0, -0.7071067811865476, -0.7071067811865476, 1.2], [0, 0, 0, 1]]
  - name: right
    intrinsics: cam_right_opencv.yaml
    depth_scale: 0.0001
    T_base_camera: [[0, 0.7071067811865476, -0.7071067811865476, 1.3], [1, 0, 0, -0.6], [0, -0.7071067811865476, -0.7071067811865476, 1.2], [0, 0, 0, 1]]
  - name: top
    intrinsics: cam_top_ros.yaml
    depth_scale: 0.0002
    T_base_camera: [[1, 0, 0, 0.5], [0, -1, 0, 0], [0, 0, -1, 1.5], [0, 0, 0, 1]]
frames: ["000000", "000001"]
timestamps: timestamps.csv       # optional: when each camera captured each frame
objects:
  - {id: 1, name: apple, role: target}
  - {id: 2, name: mug, role: obstacle, margin: 0.01}
  - {id: 4, name: cereal_box, role: obstacle}
  - {id: 7, name: tablecloth_fold, role: ignore}
