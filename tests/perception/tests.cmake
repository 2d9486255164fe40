# perception tests (included from tests/CMakeLists.txt: paths are relative to tests/)
# every tests/perception/*_test.cpp belongs to perception_tests (sources mirror perception/src)
file(GLOB PERCEPTION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/perception/*_test.cpp)
# PCL is the reference the cleaning and plane stages are checked against (cloud_filters_test.cpp);
# its config pulls in VTK, which on Debian needs MPI's C component found first
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search filters sample_consensus segmentation)
tangent_add_test(perception_tests
  SOURCES ${PERCEPTION_TEST_SOURCES}
  LIBS tangent::perception ${PCL_LIBRARIES})
# scene_yaml_test.cpp tests perception's internal scene.yaml pieces
target_include_directories(perception_tests PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
target_include_directories(perception_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(perception_tests PRIVATE ${PCL_DEFINITIONS})

# the bundled scenes end to end: golden constraint sets and accuracy against the renderer's
# ground truth (tests/golden/scenes/*.yaml; regenerate with TANGENT_UPDATE_GOLDEN=1)
tangent_add_test(scene_golden_tests
  SOURCES golden/scene_golden_test.cpp
  LIBS tangent::perception tangent_render)

# tangent scene as a user runs it: the bundled small scene, its output validated, and bad input
set(TANGENT_BIN $<TARGET_FILE:tangent>)
set(SCENE_SMALL ${PROJECT_SOURCE_DIR}/data/scenes/tabletop_small)
set(SCENE_WORK ${CMAKE_CURRENT_BINARY_DIR}/scene_cli)
add_test(NAME cli.scene_small COMMAND sh -c
  "mkdir -p '${SCENE_WORK}' && '${TANGENT_BIN}' scene '${SCENE_SMALL}' -o '${SCENE_WORK}/small.yaml' --report '${SCENE_WORK}/report'")
set_tests_properties(cli.scene_small PROPERTIES PASS_REGULAR_EXPRESSION
  "box +2 +obstacle .*down to table.*2 views, 3 boxes.*wrote .*small.yaml.*wrote report .*2 overlays")
add_test(NAME cli.scene_small_validates COMMAND ${TANGENT_BIN} validate ${SCENE_WORK}/small.yaml)
set_tests_properties(cli.scene_small_validates PROPERTIES DEPENDS cli.scene_small PASS_REGULAR_EXPRESSION "^ok")
# one thread or several: the same constraint set to the byte (apart from the creation time)
add_test(NAME cli.scene_threads_same_result COMMAND sh -c
  "mkdir -p '${SCENE_WORK}' && '${TANGENT_BIN}' scene '${SCENE_SMALL}' -q --threads 1 -o '${SCENE_WORK}/t1.yaml' && '${TANGENT_BIN}' scene '${SCENE_SMALL}' -q --threads 3 -o '${SCENE_WORK}/t3.yaml' && grep -v '^created:' '${SCENE_WORK}/t1.yaml' > '${SCENE_WORK}/t1.txt' && grep -v '^created:' '${SCENE_WORK}/t3.yaml' > '${SCENE_WORK}/t3.txt' && cmp '${SCENE_WORK}/t1.txt' '${SCENE_WORK}/t3.txt' && echo same")
set_tests_properties(cli.scene_threads_same_result PROPERTIES PASS_REGULAR_EXPRESSION "^same\n$")
add_test(NAME cli.scene_help COMMAND ${TANGENT_BIN} scene --help)
set_tests_properties(cli.scene_help PROPERTIES PASS_REGULAR_EXPRESSION "Usage: tangent scene.*--report")
# each case: copy the scene, break one thing, expect a one-line error naming the file and no output
function(scene_bad name breakage expect)
  add_test(NAME cli.scene_bad_${name} COMMAND sh -c
    "rm -rf '${SCENE_WORK}/${name}' && mkdir -p '${SCENE_WORK}' && cp -r '${SCENE_SMALL}' '${SCENE_WORK}/${name}' && cd '${SCENE_WORK}/${name}' && ${breakage} && '${TANGENT_BIN}' scene . -o out.yaml 2>&1; test $? -eq 1 && test ! -e out.yaml")
  set_tests_properties(cli.scene_bad_${name} PROPERTIES PASS_REGULAR_EXPRESSION "tangent: error: [^\n]*${expect}[^\n]*\n$")
endfunction()
scene_bad(missing_depth "rm left/depth/000000.png" "left/depth/000000.png")
scene_bad(corrupt_mask "head -c 100 ${SCENE_SMALL}/left/masks/000000.png > left/masks/000000.png" "left/masks/000000.png")
scene_bad(size_mismatch "cp ${PROJECT_SOURCE_DIR}/data/scenes/tabletop_3cam/left/masks/000000.png left/masks/000000.png" "left/masks/000000.png")
scene_bad(nan_K "sed -i '0,/K: \\[/s/K: \\[[0-9.]*/K: [.nan/' scene.yaml" "scene.yaml:[0-9]+:[0-9]+: cameras.0..K")
scene_bad(bad_rotation "sed -i '0,/T_base_camera: \\[\\[/s/T_base_camera: \\[\\[/T_base_camera: [[2, /' scene.yaml" "scene.yaml:[0-9]+:[0-9]+: cameras.0..T_base_camera")
scene_bad(no_frames "sed -i 's/^frames:.*/frames: []/' scene.yaml" "scene.yaml")
# every bundled scene file, render spec, ground truth and golden constraint set is valid
add_test(NAME cli.validate_scenes COMMAND ${TANGENT_BIN} validate
  ${PROJECT_SOURCE_DIR}/data/scenes/tabletop_3cam ${PROJECT_SOURCE_DIR}/data/scenes/tabletop_small
  ${PROJECT_SOURCE_DIR}/data/scenes/tabletop_3cam.render.yaml ${PROJECT_SOURCE_DIR}/data/scenes/tabletop_small.render.yaml
  ${PROJECT_SOURCE_DIR}/data/scenes/tabletop_3cam/ground_truth.yaml ${PROJECT_SOURCE_DIR}/data/scenes/tabletop_small/ground_truth.yaml
  ${PROJECT_SOURCE_DIR}/data/scenes/tabletop_glass_4cam ${PROJECT_SOURCE_DIR}/data/scenes/tabletop_glass_4cam.render.yaml
  ${PROJECT_SOURCE_DIR}/data/scenes/tabletop_glass_4cam/ground_truth.yaml
  ${PROJECT_SOURCE_DIR}/data/scenes/moving_box ${PROJECT_SOURCE_DIR}/data/scenes/moving_box.render.yaml
  ${PROJECT_SOURCE_DIR}/data/scenes/moving_box/ground_truth.yaml
  ${CMAKE_CURRENT_SOURCE_DIR}/golden/scenes/tabletop_3cam.yaml ${CMAKE_CURRENT_SOURCE_DIR}/golden/scenes/tabletop_small.yaml
  ${CMAKE_CURRENT_SOURCE_DIR}/golden/scenes/tabletop_glass_4cam.yaml)
set_tests_properties(cli.validate_scenes PROPERTIES PASS_REGULAR_EXPRESSION "^ok\n$")
