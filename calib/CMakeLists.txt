# tangent::calib — the camera model and its file formats; calibration boards, a synthetic board
# camera, intrinsics, hand-eye and multi-camera calibration. Knows nothing of perception or
# constraints: it links only tangent::core (Diagnostic and Result<T> in its public headers, the
# YAML reader and writer inside). OpenCV (with contrib aruco) and yaml-cpp are private: no public
# header includes them.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)
tangent_add_library(calib
  SOURCES
    src/camera_model.cpp src/camera_io.cpp
    src/detail/yaml_util.cpp src/detail/aruco_util.cpp
    src/image.cpp src/board.cpp src/synthetic.cpp src/detection.cpp
    src/intrinsics.cpp src/poses.cpp src/pose_math.cpp src/handeye.cpp src/extrinsics.cpp
  PUBLIC tangent_core Eigen3::Eigen
  PRIVATE yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_aruco)
target_include_directories(tangent_calib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
