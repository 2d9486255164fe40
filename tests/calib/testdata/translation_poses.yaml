format: tangent/poses
version: 1
# the gripper only translates: hand-eye must refuse this
poses:
  - image: 000.png
    T_base_gripper: [[1, 0, 0, 0.40], [0, 1, 0, -0.10], [0, 0, 1, 0.30], [0, 0, 0, 1]]
  - image: 001.png
    T_base_gripper: [[1, 0, 0, 0.43], [0, 1, 0, -0.10], [0, 0, 1, 0.32], [0, 0, 0, 1]]
  - image: 002.png
    T_base_gripper: [[1, 0, 0, 0.46], [0, 1, 0, -0.10], [0, 0, 1, 0.34], [0, 0, 0, 1]]
  - image: 003.png
    T_base_gripper: [[1, 0, 0, 0.49], [0, 1, 0, -0.10], [0, 0, 1, 0.30], [0, 0, 0, 1]]
  - image: 004.png
    T_base_gripper: [[1, 0, 0, 0.40], [0, 1, 0, -0.05], [0, 0, 1, 0.32], [0, 0, 0, 1]]
  - image: 005.png
    T_base_gripper: [[1, 0, 0, 0.43], [0, 1, 0, -0.05], [0, 0, 1, 0.34], [0, 0, 0, 1]]
  - image: 006.png
    T_base_gripper: [[1, 0, 0, 0.46], [0, 1, 0, -0.05], [0, 0, 1, 0.30], [0, 0, 0, 1]]
  - image: 007.png
    T_base_gripper: [[1, 0, 0, 0.49], [0, 1, 0, -0.05], [0, 0, 1, 0.32], [0, 0, 0, 1]]
  - image: 008.png
    T_base_gripper: [[1, 0, 0, 0.40], [0, 1, 0, 0.00], [0, 0, 1, 0.34], [0, 0, 0, 1]]
  - image: 009.png
    T_base_gripper: [[1, 0, 0, 0.43], [0, 1, 0, 0.00], [0, 0, 1, 0.30], [0, 0, 0, 1]]
  - image: 010.png
    T_base_gripper: [[1, 0, 0, 0.46], [0, 1, 0, 0.00], [0, 0, 1, 0.32], [0, 0, 0, 1]]
  - image: 011.png
    T_base_gripper: [[1, 0, 0, 0.49], [0, 1, 0, 0.00], [0, 0, 1, 0.34], [0, 0, 0, 1]]
