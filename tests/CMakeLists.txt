if(TANGENT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(orocos_kdl REQUIRED)  # kinematics oracle, tests only
  include(GoogleTest)

  # one test executable per module; sources mirror the library sources
  function(tangent_add_test name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main tangent_warnings)
    target_compile_definitions(${name} PRIVATE
      TANGENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      TANGENT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endfunction()

  tangent_add_test(constraints_tests
    SOURCES
      constraints/yaml_reader_test.cpp
      constraints/yaml_writer_test.cpp
      constraints/constraint_set_test.cpp
      constraints/sphere_cover_test.cpp
      constraints/robot_config_test.cpp
      constraints/malformed_test.cpp
      constraints/robot_model_test.cpp
      constraints/kinematics_test.cpp
    LIBS tangent::constraints urdfdom::urdfdom_model orocos-kdl)

  find_package(OpenCV REQUIRED COMPONENTS core calib3d)
  tangent_add_test(calib_tests
    SOURCES calib/camera_model_test.cpp calib/camera_io_test.cpp
    LIBS tangent::calib opencv_core opencv_calib3d)

  tangent_add_test(perception_tests
    SOURCES perception/scene_description_test.cpp
    LIBS tangent::perception)

  tangent_add_test(tools_tests
    SOURCES tools/validate_test.cpp
    LIBS tangent_cli)

  # the command line itself, as a user calls it
  set(TANGENT_BIN $<TARGET_FILE:tangent>)
  add_test(NAME cli.version COMMAND ${TANGENT_BIN} --version)
  set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^tangent ${PROJECT_VERSION}")
  add_test(NAME cli.validate_samples COMMAND ${TANGENT_BIN} validate
    ${PROJECT_SOURCE_DIR}/data/samples/constraints.yaml
    ${PROJECT_SOURCE_DIR}/data/samples/spheres_example.yaml
    ${PROJECT_SOURCE_DIR}/data/samples/camera.yaml
    ${PROJECT_SOURCE_DIR}/data/samples/scene
    ${PROJECT_SOURCE_DIR}/data/samples/scene/cam_right_opencv.yaml
    ${PROJECT_SOURCE_DIR}/data/samples/scene/cam_top_ros.yaml
    ${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml)
  set_tests_properties(cli.validate_samples PROPERTIES PASS_REGULAR_EXPRESSION "^ok\n$")
  add_test(NAME cli.validate_rejects COMMAND ${TANGENT_BIN} validate
    ${CMAKE_CURRENT_SOURCE_DIR}/constraints/testdata/malformed/box_rotation_det.yaml)
  set_tests_properties(cli.validate_rejects PROPERTIES WILL_FAIL TRUE)
  add_test(NAME cli.validate_message COMMAND sh -c
    "'${TANGENT_BIN}' validate '${CMAKE_CURRENT_SOURCE_DIR}/constraints/testdata/malformed/box_rotation_det.yaml'; test $? -eq 1")
  set_tests_properties(cli.validate_message PROPERTIES
    PASS_REGULAR_EXPRESSION "box_rotation_det.yaml:[0-9]+:[0-9]+: boxes\\[0\\].rotation: not a rotation: det")
  add_test(NAME cli.help COMMAND ${TANGENT_BIN} validate --help)
  set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "Usage: tangent validate")
  add_test(NAME cli.no_subcommand COMMAND ${TANGENT_BIN})
  set_tests_properties(cli.no_subcommand PROPERTIES WILL_FAIL TRUE)

  # the installed package builds a consumer with find_package(tangent)
  add_test(NAME install.consumer COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)
  set_tests_properties(install.consumer PROPERTIES TIMEOUT 900 LABELS slow)
endif()

if(TANGENT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
