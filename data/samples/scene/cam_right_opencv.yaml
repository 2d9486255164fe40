%YAML:1.0
---
image_width: 1280
image_height: 720
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.1250000000000000e+02, 0., 6.3825000000000000e+02, 0.,
       9.1180000000000000e+02, 3.6160000000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ 1.2000000000000000e-02, -2.5000000000000001e-02, 0., 0., 0. ]
