# calib tests (included from tests/CMakeLists.txt: paths are relative to tests/)
find_package(OpenCV REQUIRED COMPONENTS core calib3d aruco)
tangent_add_test(calib_tests
  SOURCES
    calib/camera_model_test.cpp calib/camera_io_test.cpp
    calib/image_test.cpp calib/board_test.cpp calib/synthetic_test.cpp calib/detection_test.cpp
    calib/intrinsics_test.cpp calib/poses_test.cpp calib/pose_math_test.cpp calib/handeye_test.cpp
    calib/extrinsics_test.cpp
  LIBS tangent::calib opencv_core opencv_calib3d opencv_aruco
  LABELS calib)
target_include_directories(calib_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/calib)

# ---- the command line, as a user calls it: board -> synthetic dataset -> intrinsics ->
# hand-eye -> extrinsics -> a scene.yaml that `tangent validate` accepts
set(CALIB_BIN $<TARGET_FILE:tangent>)
set(CALIB_OUT ${CMAKE_CURRENT_BINARY_DIR}/calib_cli)
set(CALIB_DATA ${CMAKE_CURRENT_SOURCE_DIR}/calib/testdata)
set(CALIB_BOARD ${PROJECT_SOURCE_DIR}/data/calib/charuco_9x7_30mm.yaml)
file(MAKE_DIRECTORY ${CALIB_OUT})

add_test(NAME calib.cli.board COMMAND ${CALIB_BIN} calib board --type charuco --squares 9x7 --square-size 0.03
  --marker-size 0.022 --pixels-per-square 40 -o ${CALIB_OUT}/board.png)
set_tests_properties(calib.cli.board PROPERTIES PASS_REGULAR_EXPRESSION
  "48 inner corners\nprint at 33.87 dpi.*wrote .*board.png\nwrote .*board.yaml")
add_test(NAME calib.cli.board_spec_reads COMMAND ${CALIB_BIN} calib synth --board ${CALIB_OUT}/board.yaml --views 3
  --cameras 2 --frames 2 -o ${CALIB_OUT}/tiny)
set_tests_properties(calib.cli.board_spec_reads PROPERTIES DEPENDS calib.cli.board PASS_REGULAR_EXPRESSION "wrote 4 intrinsics images")

add_test(NAME calib.cli.synth COMMAND ${CALIB_BIN} calib synth --board ${CALIB_BOARD} --views 12 --frames 6 --seed 3
  -o ${CALIB_OUT}/data)
set_tests_properties(calib.cli.synth PROPERTIES FIXTURES_SETUP calib_data PASS_REGULAR_EXPRESSION
  "wrote 13 intrinsics images, 12 hand-eye images with poses \\(eye-to-hand\\), 3 x 6 extrinsics images")

add_test(NAME calib.cli.intrinsics COMMAND ${CALIB_BIN} calib intrinsics --images ${CALIB_OUT}/data/intrinsics
  --board ${CALIB_BOARD} -o ${CALIB_OUT}/cam0.yaml --opencv ${CALIB_OUT}/cam0_opencv.yaml --ros ${CALIB_OUT}/cam0_ros.yaml)
set_tests_properties(calib.cli.intrinsics PROPERTIES FIXTURES_REQUIRED calib_data FIXTURES_SETUP calib_intrinsics
  PASS_REGULAR_EXPRESSION
  "skipped 1 image:\n  no_board.png: board not found.*  011.png  0[.]0[0-9]+  \\(4[0-9] corners\\).*views used: 12 of 13\nfx 60[12][.][0-9]+  fy 59[89][.].*RMS reprojection error: 0[.]0[0-9]+ px.*wrote .*cam0_ros.yaml\nwrote .*cam0_coverage.png")
add_test(NAME calib.cli.intrinsics_outputs_validate COMMAND ${CALIB_BIN} validate ${CALIB_OUT}/cam0.yaml
  ${CALIB_OUT}/cam0_opencv.yaml ${CALIB_OUT}/cam0_ros.yaml)
set_tests_properties(calib.cli.intrinsics_outputs_validate PROPERTIES FIXTURES_REQUIRED calib_intrinsics PASS_REGULAR_EXPRESSION "^ok\n$")

add_test(NAME calib.cli.handeye_all COMMAND ${CALIB_BIN} calib handeye --images ${CALIB_OUT}/data/handeye
  --poses ${CALIB_OUT}/data/handeye/poses.yaml --intrinsics ${CALIB_OUT}/cam0.yaml --board ${CALIB_BOARD}
  --setup eye-to-hand --method all -o ${CALIB_OUT}/handeye.yaml)
set_tests_properties(calib.cli.handeye_all PROPERTIES FIXTURES_REQUIRED "calib_data;calib_intrinsics" FIXTURES_SETUP calib_handeye
  PASS_REGULAR_EXPRESSION
  "eye-to-hand, 12 views.*  tsai .*  daniilidis .*  li .*spread between methods \\(largest pairwise difference of T_base_camera\\): 0[.][0-9]+ deg, [0-9][.][0-9]+ mm.*wrote .*handeye.yaml")

add_test(NAME calib.cli.extrinsics COMMAND ${CALIB_BIN} calib extrinsics --cameras cam0,cam1,cam2
  --images ${CALIB_OUT}/data/extrinsics
  --intrinsics ${CALIB_OUT}/cam0.yaml,${CALIB_OUT}/data/extrinsics/cam1.yaml,${CALIB_OUT}/data/extrinsics/cam2.yaml
  --board ${CALIB_BOARD} --handeye ${CALIB_OUT}/handeye.yaml -o ${CALIB_OUT}/scene.yaml)
set_tests_properties(calib.cli.extrinsics PROPERTIES FIXTURES_REQUIRED "calib_data;calib_handeye" FIXTURES_SETUP calib_scene
  PASS_REGULAR_EXPRESSION "6 frames seen by two or more cameras.*cam2 +6 +0[.]0[0-9]+ .*wrote .*scene.yaml")
add_test(NAME calib.cli.scene_validates COMMAND ${CALIB_BIN} validate ${CALIB_OUT}/scene.yaml)
set_tests_properties(calib.cli.scene_validates PROPERTIES FIXTURES_REQUIRED calib_scene PASS_REGULAR_EXPRESSION "^ok\n$")

# the same chain with a fisheye as the calibrated camera: --model fisheye in synth and intrinsics,
# the fisheye camera file in all three formats, and hand-eye through the fisheye model
add_test(NAME calib.cli.synth_fisheye COMMAND ${CALIB_BIN} calib synth --board ${CALIB_BOARD} --model fisheye --views 14
  --cameras 2 --frames 3 --seed 5 -o ${CALIB_OUT}/fisheye)
set_tests_properties(calib.cli.synth_fisheye PROPERTIES FIXTURES_SETUP calib_fisheye_data PASS_REGULAR_EXPRESSION
  "wrote 15 intrinsics images, 14 hand-eye images")
add_test(NAME calib.cli.intrinsics_fisheye COMMAND ${CALIB_BIN} calib intrinsics --model fisheye
  --images ${CALIB_OUT}/fisheye/intrinsics --board ${CALIB_BOARD} -o ${CALIB_OUT}/fisheye_cam0.yaml
  --opencv ${CALIB_OUT}/fisheye_cam0_opencv.yaml --ros ${CALIB_OUT}/fisheye_cam0_ros.yaml)
set_tests_properties(calib.cli.intrinsics_fisheye PROPERTIES FIXTURES_REQUIRED calib_fisheye_data
  FIXTURES_SETUP calib_fisheye_intrinsics PASS_REGULAR_EXPRESSION
  "views used: ([89]|1[0-4]) of 15\nfx 28[5-7][.][0-9]+  fy 28[5-7][.][0-9]+  cx 42[0-3][.][0-9]+  cy (39[89]|40[01])[.][0-9]+\nfisheye distortion \\(k1 k2 k3 k4\\): [-0-9. ]+\nRMS reprojection error: 0[.][0-9]+ px")
add_test(NAME calib.cli.intrinsics_fisheye_outputs COMMAND sh -c
  "'${CALIB_BIN}' validate '${CALIB_OUT}/fisheye_cam0.yaml' '${CALIB_OUT}/fisheye_cam0_opencv.yaml' '${CALIB_OUT}/fisheye_cam0_ros.yaml' && grep -h 'model: fisheye\\|fisheye_model: 1\\|distortion_model: equidistant' '${CALIB_OUT}/fisheye_cam0.yaml' '${CALIB_OUT}/fisheye_cam0_opencv.yaml' '${CALIB_OUT}/fisheye_cam0_ros.yaml'")
set_tests_properties(calib.cli.intrinsics_fisheye_outputs PROPERTIES FIXTURES_REQUIRED calib_fisheye_intrinsics
  PASS_REGULAR_EXPRESSION "^ok\ndistortion: {model: fisheye, coeffs: [^\n]+}\nfisheye_model: 1\ndistortion_model: equidistant\n$")
add_test(NAME calib.cli.handeye_fisheye COMMAND ${CALIB_BIN} calib handeye --images ${CALIB_OUT}/fisheye/handeye
  --poses ${CALIB_OUT}/fisheye/handeye/poses.yaml --intrinsics ${CALIB_OUT}/fisheye_cam0.yaml --board ${CALIB_BOARD}
  --setup eye-to-hand --method park -o ${CALIB_OUT}/fisheye_handeye.yaml)
set_tests_properties(calib.cli.handeye_fisheye PROPERTIES FIXTURES_REQUIRED "calib_fisheye_data;calib_fisheye_intrinsics"
  PASS_REGULAR_EXPRESSION "eye-to-hand, [0-9]+ views.*wrote .*fisheye_handeye.yaml")

# bad input: one line naming the file (and line, key), exit 1, no output file left behind
function(calib_cli_refuses name regex)
  string(REPLACE ";" " " args "${ARGN}")
  add_test(NAME calib.cli.${name} COMMAND sh -c
    "rm -f '${CALIB_OUT}/never.yaml'; '${CALIB_BIN}' ${args} -o '${CALIB_OUT}/never.yaml' 2>&1; test $? -eq 1 && test ! -e '${CALIB_OUT}/never.yaml'")
  set_tests_properties(calib.cli.${name} PROPERTIES FIXTURES_REQUIRED "calib_data;calib_intrinsics" RESOURCE_LOCK calib_never
    PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
set(HE_ARGS calib handeye --intrinsics ${CALIB_OUT}/cam0.yaml --board ${CALIB_BOARD} --setup eye-in-hand)
calib_cli_refuses(handeye_malformed_poses
  "^tangent: error: [^\n]*bad_poses.yaml:5:62: poses\\[0\\].T_base_gripper\\[2\\]\\[3\\]: must be a finite number, got 'nan'\n$"
  ${HE_ARGS} --images ${CALIB_OUT}/data/handeye --poses ${CALIB_DATA}/bad_poses.yaml)
calib_cli_refuses(handeye_pose_without_image
  "^tangent: error: [^\n]*unpaired_poses.yaml:6:5: poses\\[1\\].image: no image 'missing.png' in [^\n]*handeye\n$"
  ${HE_ARGS} --images ${CALIB_OUT}/data/handeye --poses ${CALIB_DATA}/unpaired_poses.yaml)
calib_cli_refuses(handeye_image_without_pose
  "^tangent: error: [^\n]*intrinsics/no_board.png:0:0: image has no robot pose in [^\n]*poses.yaml \\(robot poses and images must pair up\\)\n$"
  ${HE_ARGS} --images ${CALIB_OUT}/data/intrinsics --poses ${CALIB_OUT}/data/handeye/poses.yaml)
calib_cli_refuses(handeye_translations_only
  "tangent: error: [^\n]*translation_poses.yaml:0:0: degenerate robot motion: the gripper barely rotates between poses \\(largest rotation 0.00 deg\\)"
  ${HE_ARGS} --images ${CALIB_OUT}/data/handeye --poses ${CALIB_DATA}/translation_poses.yaml)
calib_cli_refuses(handeye_ambiguous_chessboard
  "^tangent: error: [^\n]*chessboard_8x6_corners.yaml:0:0: squares: a chessboard with 8 x 6 inner corners looks the same turned by 180 degrees"
  calib handeye --intrinsics ${CALIB_OUT}/cam0.yaml --board ${CALIB_DATA}/chessboard_8x6_corners.yaml --setup eye-in-hand
  --images ${CALIB_OUT}/data/handeye --poses ${CALIB_OUT}/data/handeye/poses.yaml)
calib_cli_refuses(intrinsics_bad_board_every_problem
  "^tangent: error: [^\n]*bad_board.yaml:4:7: type: unknown board type 'hexagons' \\(expected charuco or chessboard\\)\ntangent: error: [^\n]*bad_board.yaml:6:14: square_size: must be a finite number, got 'nan'\n$"
  calib intrinsics --images ${CALIB_OUT}/data/intrinsics --board ${CALIB_DATA}/bad_board.yaml)
calib_cli_refuses(intrinsics_too_few_views
  "skipped 1 image:.*\ntangent: error: [^\n]*intrinsics:0:0: need at least 40 usable board views, found 12\n$"
  calib intrinsics --images ${CALIB_OUT}/data/intrinsics --board ${CALIB_BOARD} --min-views 40)
calib_cli_refuses(intrinsics_no_images
  "^tangent: error: /no/images:0:0: image folder not found\n$"
  calib intrinsics --images /no/images --board ${CALIB_BOARD})
calib_cli_refuses(intrinsics_missing_output_folder
  "^tangent: error: /no/dir/cam.yaml:0:0: --coverage: folder does not exist"
  calib intrinsics --images ${CALIB_OUT}/data/intrinsics --board ${CALIB_BOARD} --coverage /no/dir/cam.yaml)
calib_cli_refuses(extrinsics_eye_in_hand_reference
  "^tangent: error: [^\n]*handeye_truth_in_hand.yaml:0:0: setup: an eye-in-hand result"
  calib extrinsics --cameras a,b --images ${CALIB_OUT}/data/extrinsics --intrinsics ${CALIB_OUT}/cam0.yaml,${CALIB_OUT}/cam0.yaml
  --board ${CALIB_BOARD} --handeye ${CALIB_DATA}/handeye_truth_in_hand.yaml)
calib_cli_refuses(extrinsics_intrinsics_count
  "^tangent: error: --intrinsics: give one intrinsics file per camera \\(3\\), got 2\n$"
  calib extrinsics --cameras cam0,cam1,cam2 --images ${CALIB_OUT}/data/extrinsics --intrinsics ${CALIB_OUT}/cam0.yaml,${CALIB_OUT}/cam0.yaml
  --board ${CALIB_BOARD} --handeye ${CALIB_DATA}/handeye_truth_in_hand.yaml)
add_test(NAME calib.cli.board_nan COMMAND sh -c "'${CALIB_BIN}' calib board --square-size nan -o '${CALIB_OUT}/nan.png' 2>&1; test $? -ne 0 && test ! -e '${CALIB_OUT}/nan.png'")
set_tests_properties(calib.cli.board_nan PROPERTIES PASS_REGULAR_EXPRESSION "--square-size: 'nan' is not a finite number")
add_test(NAME calib.cli.board_marker_too_big COMMAND sh -c "'${CALIB_BIN}' calib board --square-size 0.02 --marker-size 0.03 -o '${CALIB_OUT}/big.png' 2>&1; test $? -eq 1")
set_tests_properties(calib.cli.board_marker_too_big PROPERTIES PASS_REGULAR_EXPRESSION
  "^tangent: error: board: marker_size must be finite, > 0 and smaller than square_size\n$")
foreach(sub board synth intrinsics handeye extrinsics)
  add_test(NAME calib.cli.help_${sub} COMMAND ${CALIB_BIN} calib ${sub} --help)
  set_tests_properties(calib.cli.help_${sub} PROPERTIES PASS_REGULAR_EXPRESSION "Usage: .*calib ${sub}")
endforeach()

# every command-line test above carries the calib label too: `ctest -L calib` runs the area
get_property(calib_all_tests DIRECTORY PROPERTY TESTS)
list(FILTER calib_all_tests INCLUDE REGEX "^calib[.]")
set_tests_properties(${calib_all_tests} PROPERTIES LABELS calib)
# tangent validate knows the calibration files too
add_test(NAME cli.validate_board COMMAND $<TARGET_FILE:tangent> validate ${PROJECT_SOURCE_DIR}/data/calib/charuco_9x7_30mm.yaml)
set_tests_properties(cli.validate_board PROPERTIES PASS_REGULAR_EXPRESSION "^ok\n$" LABELS calib)
# the whole chain: calibrate a synthetic rig, then run the scene pipeline with the calibrated cameras
add_test(NAME cli.calib_to_scene_demo COMMAND bash ${PROJECT_SOURCE_DIR}/tools/demo_calib_scene.sh
  ${CMAKE_CURRENT_BINARY_DIR}/calib_demo $<TARGET_FILE:tangent>)
set_tests_properties(cli.calib_to_scene_demo PROPERTIES LABELS "calib;heavy" TIMEOUT 600
  PASS_REGULAR_EXPRESSION "ok\n.*box +2 +obstacle .*3 views, 3 boxes")
