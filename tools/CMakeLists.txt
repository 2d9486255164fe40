find_package(CLI11 REQUIRED)

# the command implementations, linked by the binary and by the CLI tests
add_library(tangent_cli STATIC tangent/validate.cpp tangent/robot_cmd.cpp tangent/spheres_cmd.cpp tangent/filter_cmd.cpp)
target_include_directories(tangent_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tangent)
target_link_libraries(tangent_cli PUBLIC tangent_perception tangent_constraints tangent_calib
  PRIVATE assimp::assimp tangent_warnings)

add_executable(tangent tangent/main.cpp)
target_link_libraries(tangent PRIVATE tangent_cli CLI11::CLI11 tangent_warnings)
target_compile_definitions(tangent PRIVATE TANGENT_VERSION="${PROJECT_VERSION}")
install(TARGETS tangent RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
