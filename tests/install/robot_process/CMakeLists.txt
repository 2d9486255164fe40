# A robot-side control process: it links only the filter's component. run_consumer.cmake configures
# it with OpenCV, PNG, PCL and assimp made unfindable, so asking the package for anything more
# than tangent::constraints' own dependencies fails this test.
cmake_minimum_required(VERSION 3.22)
project(tangent_robot_process LANGUAGES CXX)
find_package(tangent 0.1 REQUIRED COMPONENTS constraints)
foreach(t tangent::calib tangent::perception tangent::robot_tools)
  if(TARGET ${t})
    message(FATAL_ERROR "find_package(tangent COMPONENTS constraints) also loaded ${t}")
  endif()
endforeach()
add_executable(robot_process main.cpp)
target_link_libraries(robot_process PRIVATE tangent::constraints)
