# Google Benchmark targets (TANGENT_BUILD_BENCHMARKS=ON); not part of ctest: figures, not tests.
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
add_executable(kinematics_benchmark kinematics_benchmark.cpp)
target_link_libraries(kinematics_benchmark PRIVATE tangent::constraints benchmark::benchmark urdfdom::urdfdom_model
  orocos-kdl tangent_warnings)
target_compile_definitions(kinematics_benchmark PRIVATE TANGENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(filter_benchmark filter_benchmark.cpp)
target_link_libraries(filter_benchmark PRIVATE tangent::constraints benchmark::benchmark tangent_warnings)
target_compile_definitions(filter_benchmark PRIVATE TANGENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(filter_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_executable(obb_benchmark obb_benchmark.cpp)
target_link_libraries(obb_benchmark PRIVATE tangent::perception benchmark::benchmark tangent_warnings)
