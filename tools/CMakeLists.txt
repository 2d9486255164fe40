find_package(CLI11 REQUIRED)

# the synthetic renderer behind `tangent render` and the accuracy tests (not installed)
add_subdirectory(render)
# the 3D HTML pages behind `tangent view` and `tangent scene --html` (three.js from npm)
add_subdirectory(view)
# `tangent eval` needs MuJoCo (found at the top level; Debian: libmujoco-dev); without it the rest builds
if(mujoco_FOUND)
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
  add_subdirectory(eval)
else()
  message(WARNING "MuJoCo not found (apt-get install libmujoco-dev): building without `tangent eval`")
endif()

# The command implementations, linked by the binary and by the CLI tests. An OBJECT library, so
# that command files which only register themselves (cli_common.hpp) are never dropped by the
# linker; every tools/tangent/*.cpp except main.cpp belongs to it.
file(GLOB TANGENT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tangent/*.cpp)
list(REMOVE_ITEM TANGENT_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tangent/main.cpp)
add_library(tangent_cli OBJECT ${TANGENT_CLI_SOURCES})
target_include_directories(tangent_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tangent)
target_link_libraries(tangent_cli PUBLIC tangent_perception tangent_constraints tangent_robot_tools tangent_calib CLI11::CLI11
  PRIVATE assimp::assimp tangent_warnings)
target_link_libraries(tangent_cli PUBLIC tangent_render tangent_live tangent_view)
if(TARGET tangent_eval)
  target_sources(tangent_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/eval/eval_cmd.cpp)
  target_link_libraries(tangent_cli PUBLIC tangent_eval)
endif()

add_executable(tangent tangent/main.cpp)
target_link_libraries(tangent PRIVATE tangent_cli CLI11::CLI11 tangent_warnings)
target_compile_definitions(tangent_cli PUBLIC TANGENT_VERSION="${PROJECT_VERSION}")
install(TARGETS tangent RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
