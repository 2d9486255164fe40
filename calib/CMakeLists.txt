# tangent::calib — the camera model and its file formats; calibration boards, a synthetic board
# camera, intrinsics, hand-eye and multi-camera calibration. Knows nothing of perception or
# constraints. OpenCV (with contrib aruco) is private: no public header includes it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)
tangent_add_library(calib
  SOURCES
    src/camera_model.cpp src/camera_io.cpp
    src/detail/yaml_util.cpp src/detail/aruco_util.cpp
    src/image.cpp src/board.cpp src/synthetic.cpp src/detection.cpp
    src/intrinsics.cpp src/poses.cpp src/handeye.cpp src/extrinsics.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_aruco)
target_include_directories(tangent_calib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
