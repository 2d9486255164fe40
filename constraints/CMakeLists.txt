# tangent::constraints — constraint sets, sphere covers, robot configs (and later the robot model
# and the ATACOM runtime). Must never link OpenCV or PCL: it goes into 1 kHz robot processes.
add_library(tangent_constraints
  src/diagnostic.cpp
  src/yaml_reader.cpp
  src/yaml_writer.cpp
  src/constraint_set.cpp
  src/sphere_cover.cpp
  src/robot_config.cpp
)
add_library(tangent::constraints ALIAS tangent_constraints)
set_target_properties(tangent_constraints PROPERTIES EXPORT_NAME constraints OUTPUT_NAME tangent_constraints)
target_include_directories(tangent_constraints PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tangent_constraints
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE $<BUILD_INTERFACE:tangent_warnings>)
target_compile_features(tangent_constraints PUBLIC cxx_std_17)

install(TARGETS tangent_constraints EXPORT tangentTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
