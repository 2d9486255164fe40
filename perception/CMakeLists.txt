# tangent::perception — depth/mask I/O, scene description, lifting, multi-view fusion, filtering,
# table plane, minimum oriented boxes, the scene pipeline. Uses constraints only for the
# constraint-set model and calib only for the camera model. OpenCV (image decoding) and libpng
# stay private and out of the public headers. The cleaning and plane stages implement PCL's
# definitions without PCL (a grid kNN and a sub-sampled RANSAC are several times faster, and
# consumers do not inherit PCL's VTK and MPI); tests check them against PCL itself.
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
