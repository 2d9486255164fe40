# tangent::perception — depth/mask I/O, scene description, lifting, multi-view fusion, filtering,
# table plane, minimum oriented boxes, the scene pipeline. Uses constraints only for the
# constraint-set model and calib only for the camera model. OpenCV (image decoding) and PCL
# (filters) stay private and out of the public headers.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
# palette PNG masks are read with libpng: cv::imread would turn their indices (= ids) into colours
find_package(PNG REQUIRED)
# PCL's config pulls in VTK, which on Debian needs MPI's C component found first
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search filters sample_consensus segmentation surface)

# every perception/src/*.cpp belongs to the library
file(GLOB PERCEPTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tangent_add_library(perception
  SOURCES ${PERCEPTION_SOURCES}
  PUBLIC tangent_constraints tangent_calib
  PRIVATE yaml-cpp opencv_core opencv_imgcodecs opencv_imgproc PNG::PNG ${PCL_LIBRARIES})
target_include_directories(tangent_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tangent_perception PRIVATE ${PCL_DEFINITIONS})
