cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's config (used by the tests as a reference) pulls in VTK, which needs MPI's C component on Debian.
project(tangent VERSION 0.1.0 LANGUAGES C CXX)

option(TANGENT_BUILD_TESTS "Build the test suite" ON)
option(TANGENT_BUILD_BENCHMARKS "Build the Google Benchmark targets" OFF)
option(TANGENT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(TANGENT_WERROR "Treat warnings on tangent targets as errors" OFF)
option(TANGENT_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(TANGENT_BUILD_PYTHON "Build the Python module (pybind11), where Python 3 and pybind11 are found" ON)
option(TANGENT_TSAN "Build with -fsanitize=thread (tools/tsan.sh: the tests of code shared between threads)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(TANGENT_CCACHE ccache)
if(TANGENT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${TANGENT_CCACHE})
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/TangentLibrary.cmake)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(Threads REQUIRED)
find_package(TinyXML REQUIRED)  # cmake/FindTinyXML.cmake: the SRDF reader's XML parser
# MuJoCo for `tangent eval` only (tools/eval; the tests use its target too)
find_package(mujoco QUIET)

# Warnings live on an interface target that only our own targets link, so consumers of the
# installed package do not inherit them.
add_library(tangent_warnings INTERFACE)
target_compile_options(tangent_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(TANGENT_WERROR)
  target_compile_options(tangent_warnings INTERFACE -Werror)
endif()

if(TANGENT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TANGENT_TSAN)
  if(TANGENT_SANITIZE)
    message(FATAL_ERROR "TANGENT_TSAN and TANGENT_SANITIZE cannot be combined (ThreadSanitizer excludes ASan)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(TANGENT_BUILD_FUZZERS)
  # coverage instrumentation for our code; the fuzz targets add the libFuzzer driver
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(constraints)
add_subdirectory(calib)
add_subdirectory(perception)
add_subdirectory(live)
add_subdirectory(tools)
set(TANGENT_PYTHON_BUILT OFF)
if(TANGENT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(TANGENT_BUILD_TESTS OR TANGENT_BUILD_BENCHMARKS OR TANGENT_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests)
endif()

# exported package: find_package(tangent [COMPONENTS ...]) gives tangent::core, tangent::constraints,
# tangent::robot_tools, tangent::calib and tangent::perception, one export set each (TangentLibrary.cmake)
configure_package_config_file(cmake/tangentConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/tangentConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tangent)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tangentConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tangentConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/tangentConfigVersion.cmake
  cmake/FindTinyXML.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tangent)
