format: tangent/poses
version: 1
poses:
  - image: 000.png
    T_base_gripper: [[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0.3], [0, 0, 0, 1]]
  - image: missing.png
    T_base_gripper: [[1, 0, 0, 0.5], [0, 1, 0, 0.1], [0, 0, 1, 0.3], [0, 0, 0, 1]]
