format: tangent/scene
version: 1
frame: base
cameras:
  - name: left
    width: 640
    height: 480
    K: [600, 0, 320, 0, 600, 240, 0, 0, 1]
    distortion: {model: fisheye, coeffs: [0.1, 0, 0, 0, 0]}
    depth_scale: 0.001
    T_base_camera: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]]
frames: ["000000"]
