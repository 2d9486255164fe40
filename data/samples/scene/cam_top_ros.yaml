image_width: 1280
image_height: 720
camera_name: top
camera_matrix:
  rows: 3
  cols: 3
  data: [905.3, 0, 641.2, 0, 905.9, 358.8, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0, 0, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [905.3, 0, 641.2, 0, 0, 905.9, 358.8, 0, 0, 0, 1, 0]
