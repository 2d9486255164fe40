format: tangent/handeye
version: 1
setup: eye-in-hand
method: park
T_gripper_camera: [[1, 0, 0, 0.06], [0, 1, 0, -0.015], [0, 0, 1, 0.045], [0, 0, 0, 1]]
T_base_board: [[1, 0, 0, 0.55], [0, -1, 0, -0.1], [0, 0, -1, 0], [0, 0, 0, 1]]
