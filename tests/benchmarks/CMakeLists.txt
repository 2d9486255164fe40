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

# the scene pipeline, and its Open3D 0.16 peer (Debian libopen3d-dev) when Open3D is installed
add_executable(scene_benchmark scene_benchmark.cpp)
target_link_libraries(scene_benchmark PRIVATE tangent::perception benchmark::benchmark tangent_warnings)
target_compile_definitions(scene_benchmark PRIVATE TANGENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(Open3D QUIET)
if(Open3D_FOUND)
  # Open3D's headers do not pass our warning set: its own object library, without
  # tangent_warnings (imported include directories are system includes)
  add_library(scene_benchmark_open3d OBJECT open3d_pipeline.cpp)
  target_link_libraries(scene_benchmark_open3d PUBLIC tangent::perception Open3D::Open3D)
  find_package(OpenMP COMPONENTS CXX QUIET)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(scene_benchmark_open3d PUBLIC OpenMP::OpenMP_CXX)
    target_compile_definitions(scene_benchmark_open3d PUBLIC TANGENT_BENCH_OPENMP)
  endif()
  target_compile_definitions(scene_benchmark PRIVATE TANGENT_BENCH_OPEN3D)
  target_link_libraries(scene_benchmark PRIVATE scene_benchmark_open3d)
else()
  message(STATUS "scene_benchmark: Open3D not found (apt-get install libopen3d-dev), "
                 "building it without the Open3D comparison")
endif()

# the inputs that once made the pipeline slow (issue #10), per stage against the default scene,
# and the cleaning and plane stages beside PCL's VoxelGrid + StatisticalOutlierRemoval and
# SACSegmentation: PCL is linked into this executable only (the library implements PCL's
# definitions itself; perception/README.md#pcl-the-reference-not-a-dependency).
# Debian's PCL config pulls in VTK, which needs MPI's C component found first.
add_executable(slow_input_benchmark slow_input_benchmark.cpp)
target_link_libraries(slow_input_benchmark PRIVATE tangent::perception benchmark::benchmark tangent_warnings)
target_compile_definitions(slow_input_benchmark PRIVATE TANGENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# the connected components are internal to perception (src/detail/clusters.hpp)
target_include_directories(slow_input_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
find_package(MPI COMPONENTS C QUIET)
find_package(PCL 1.10 QUIET COMPONENTS common kdtree search filters sample_consensus segmentation)
if(PCL_FOUND)
  target_include_directories(slow_input_benchmark SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(slow_input_benchmark PRIVATE TANGENT_BENCH_PCL ${PCL_DEFINITIONS})
  target_link_libraries(slow_input_benchmark PRIVATE ${PCL_LIBRARIES})
else()
  message(STATUS "slow_input_benchmark: PCL not found (apt-get install libpcl-dev), "
                 "building it without the PCL comparison")
endif()

# live mode: frame set -> snapshot (stages) beside the offline pipeline, filter steps with
# snapshot swaps, snapshot -> visible in the filter, and the robot link's round trip
add_executable(live_benchmark live_benchmark.cpp)
target_link_libraries(live_benchmark PRIVATE tangent::live benchmark::benchmark tangent_warnings)
target_compile_definitions(live_benchmark PRIVATE TANGENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(live_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# the Python module's cost per filter step beside the C++ step, in one process (an embedded
# interpreter imports the module built into ${CMAKE_BINARY_DIR}/python)
if(TANGENT_PYTHON_BUILT)
  set(Python3_EXECUTABLE ${TANGENT_PYTHON_EXECUTABLE})
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python3 COMPONENTS Interpreter Development.Embed REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)  # its imported targets are per folder
  add_executable(python_benchmark python_benchmark.cpp)
  target_link_libraries(python_benchmark PRIVATE tangent_cli pybind11::embed benchmark::benchmark tangent_warnings)
  target_compile_definitions(python_benchmark PRIVATE TANGENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TANGENT_PYTHON_DIR="${CMAKE_BINARY_DIR}/python")
  add_dependencies(python_benchmark tangent_python)
endif()
