# tangent_render: the synthetic renderer behind `tangent render` and the accuracy tests. It ray-casts
# analytic shapes and meshes on a table into depth, instance masks and RGB for several cameras,
# applies a seeded depth-camera noise model, and writes a scene folder (perception/README.md#scene-folder) plus ground
# truth. A development tool, not part of the installed package. libpng writes the PNGs directly
# because OpenCV cannot write palette (DAVIS-style) PNGs and we want one writer for every image.
find_package(PNG REQUIRED)

file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tangent_render STATIC ${RENDER_SOURCES})
target_include_directories(tangent_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tangent_render
  PUBLIC tangent_perception tangent_calib tangent_constraints tangent_robot_tools
  PRIVATE yaml-cpp PNG::PNG tangent_warnings)
target_compile_features(tangent_render PUBLIC cxx_std_17)
# perception's internal scene.yaml pieces (object keys, distortion) that render specs share
target_include_directories(tangent_render PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
