# tangent::perception — scene descriptions (later: depth/mask I/O, lifting, fusion, boxes).
# Uses constraints only for the constraint-set model and calib only for the camera model.
add_library(tangent_perception
  src/scene_description.cpp
)
add_library(tangent::perception ALIAS tangent_perception)
set_target_properties(tangent_perception PROPERTIES EXPORT_NAME perception OUTPUT_NAME tangent_perception)
target_include_directories(tangent_perception PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tangent_perception
  PUBLIC tangent_constraints tangent_calib
  PRIVATE yaml-cpp $<BUILD_INTERFACE:tangent_warnings>)
target_compile_features(tangent_perception PUBLIC cxx_std_17)
install(TARGETS tangent_perception EXPORT tangentTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
