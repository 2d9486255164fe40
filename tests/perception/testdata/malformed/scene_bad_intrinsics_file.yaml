format: tangent/scene
version: 1
frame: base
cameras:
  - name: left
    width: 640
    height: 480
    intrinsics: bad_ros_camera.yaml
    depth_scale: 0.001
    T_base_camera: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]]
frames: ["000000"]
