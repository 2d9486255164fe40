# tangent::calib — the camera model and its file formats (later: intrinsics, hand-eye and
# multi-camera calibration). Knows nothing of perception or constraints.
tangent_add_library(calib
  SOURCES src/camera_model.cpp src/camera_io.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp)
