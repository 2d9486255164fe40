# tangent_eval: `tangent eval`, the seed paper's experiments in closed loop in MuJoCo (README.md
# here). MuJoCo stays in this folder: tangent::constraints and the control path never see it.
file(GLOB EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tangent_eval STATIC ${EVAL_SOURCES})
target_include_directories(tangent_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tangent_eval PUBLIC tangent_constraints
  PRIVATE tangent_live tangent_render mujoco::mujoco opencv_core opencv_imgproc opencv_imgcodecs tangent_warnings)
target_include_directories(tangent_eval SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_features(tangent_eval PUBLIC cxx_std_17)
