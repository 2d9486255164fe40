# tangent::perception — depth/mask I/O, scene description, lifting, multi-view fusion, filtering,
# table plane, minimum oriented boxes, the scene pipeline. Uses constraints only for the
# constraint-set model and calib only for the camera model. OpenCV (image decoding) and libpng
# stay private and out of the public headers. PCL is not linked: the voxel grid, the statistical
# outlier removal and the RANSAC plane (src/cloud_filters.cpp) are our implementations of PCL's
# definitions, because Debian's PCL config drags VTK and MPI into every consumer, and they measure
# faster than PCL (tests/benchmarks/slow_input_benchmark.cpp). PCL is only the tests' reference
# (tests/perception/cloud_filters_test.cpp) and the benchmark's baseline; see
# perception/README.md#pcl-the-reference-not-a-dependency.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
# palette PNG masks are read with libpng: cv::imread would turn their indices (= ids) into colours
find_package(PNG REQUIRED)

# every perception/src/*.cpp and src/detail/*.cpp belongs to the library; src/detail/ headers are
# internal (never installed), shared only with the renderer in tools/render
file(GLOB PERCEPTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/detail/*.cpp)
tangent_add_library(perception
  SOURCES ${PERCEPTION_SOURCES}
  PUBLIC tangent_constraints tangent_calib
  PRIVATE yaml-cpp opencv_core opencv_imgcodecs opencv_imgproc PNG::PNG)
target_include_directories(tangent_perception PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
