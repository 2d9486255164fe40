# calib tests (included from tests/CMakeLists.txt: paths are relative to tests/)
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
tangent_add_test(calib_tests
  SOURCES calib/camera_model_test.cpp calib/camera_io_test.cpp
  LIBS tangent::calib opencv_core opencv_calib3d)

