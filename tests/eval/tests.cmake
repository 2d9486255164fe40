# included from tests/CMakeLists.txt when tangent_eval is built (MuJoCo found)
tangent_add_test(eval_tests
  SOURCES eval/air_hockey_test.cpp eval/episode_table_test.cpp eval/fr3_scene_test.cpp eval/manipulation_test.cpp
    eval/mujoco_util_test.cpp eval/plot_test.cpp eval/report_test.cpp
  LIBS tangent_eval tangent_cli mujoco::mujoco opencv_imgcodecs
  LABELS eval)
target_include_directories(eval_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/eval/src)

# the command as a user runs it: a short smoke version of the air hockey task, both conditions,
# the report merging them, and the replay page of one trajectory
set(EVAL_DIR ${CMAKE_CURRENT_BINARY_DIR}/eval_smoke)
add_test(NAME eval.air_hockey_smoke COMMAND sh -c
  "rm -rf '${EVAL_DIR}' && '${TANGENT_BIN}' eval air-hockey --episodes 3 --checkpoints 1,5 --trajectories 1 -o '${EVAL_DIR}' --no-report && '${TANGENT_BIN}' eval air-hockey --episodes 3 --checkpoints 1,5 --unsafe -o '${EVAL_DIR}' --trajectories 1 && test -s '${EVAL_DIR}/plots/air-hockey.png'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(eval.air_hockey_smoke PROPERTIES LABELS eval PASS_REGULAR_EXPRESSION
  "air-hockey +filtered +ckpt-5 +3 .*air-hockey +unsafe +ckpt-5 +3 .*wrote .*summary.md")
add_test(NAME eval.air_hockey_view_replay COMMAND ${TANGENT_BIN} view replay
  ${EVAL_DIR}/trajectories/air-hockey-unsafe-ckpt-1-ep00000.csv --robot ${PROJECT_SOURCE_DIR}/data/robots/iiwa14/iiwa14.yaml
  --constraints ${PROJECT_SOURCE_DIR}/data/replay/air_hockey.yaml --config ${PROJECT_SOURCE_DIR}/data/filters/air_hockey_challenge.yaml
  -o ${EVAL_DIR}/replay.html)
set_tests_properties(eval.air_hockey_view_replay PROPERTIES LABELS eval DEPENDS eval.air_hockey_smoke
  PASS_REGULAR_EXPRESSION "wrote .*replay.html")
add_test(NAME eval.help COMMAND ${TANGENT_BIN} eval air-hockey --help)
set_tests_properties(eval.help PROPERTIES LABELS eval PASS_REGULAR_EXPRESSION "--shard.*--unsafe|--unsafe.*--shard")
add_test(NAME eval.bad_shard COMMAND sh -c "'${TANGENT_BIN}' eval air-hockey --shard 2of3 -o /tmp/never 2>&1; test $? -eq 1")
set_tests_properties(eval.bad_shard PROPERTIES LABELS eval
  PASS_REGULAR_EXPRESSION "^tangent: error: --shard: expected i/N \\(for example 0/4\\), got \"2of3\"")
add_test(NAME eval.report_missing COMMAND sh -c "'${TANGENT_BIN}' eval report /no/folder 2>&1; test $? -eq 1")
set_tests_properties(eval.report_missing PROPERTIES LABELS eval PASS_REGULAR_EXPRESSION "^tangent: error: /no/folder:0:0: not a folder")

# (labelled heavy too: minutes under ASan, so tools/sanitize.sh leaves them to the normal suite)
# the table-top tasks as a user runs them: one episode per scenario of the hardest task, perception
# in the loop at a small camera size, then the unsafe baseline and the report merging both
set(PICK_DIR ${CMAKE_CURRENT_BINARY_DIR}/pick_smoke)
add_test(NAME eval.pick_smoke COMMAND sh -c
  "rm -rf '${PICK_DIR}' && '${TANGENT_BIN}' eval pick-object-hard --episodes 1 --camera 160x120 -o '${PICK_DIR}' --no-report && '${TANGENT_BIN}' eval pick-object-hard --episodes 1 --unsafe -o '${PICK_DIR}' && test -s '${PICK_DIR}/plots/pick-object-hard.png'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(eval.pick_smoke PROPERTIES LABELS "eval;heavy" TIMEOUT 600 PASS_REGULAR_EXPRESSION
  "pick-object-hard +filtered +level-1 +1 .*pick-object-hard +unsafe +level-2 +1 .*wrote .*summary.md")
add_test(NAME eval.pick_bad_camera COMMAND sh -c "'${TANGENT_BIN}' eval pick-fruit-easy --camera 240 -o /tmp/never 2>&1; test $? -eq 1")
set_tests_properties(eval.pick_bad_camera PROPERTIES LABELS eval
  PASS_REGULAR_EXPRESSION "^tangent: error: --camera: expected WIDTHxHEIGHT")

# the Dask launcher (tools/eval/dask_eval.py) on local clusters of two workers
add_test(NAME eval.dask COMMAND /usr/bin/python3 -B -m pytest -p no:cacheprovider -q ${CMAKE_CURRENT_SOURCE_DIR}/eval/test_dask_eval.py)
set_tests_properties(eval.dask PROPERTIES LABELS "eval;python;heavy" TIMEOUT 600
  ENVIRONMENT "TANGENT_BIN=$<TARGET_FILE:tangent>;TANGENT_ROOT=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
  FAIL_REGULAR_EXPRESSION "skipped")
# the other two table-top tasks, one episode per scenario each (the fruit task has one scenario)
foreach(task pick-fruit-easy pick-ball-medium)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${task}_smoke)
  add_test(NAME eval.${task}_smoke COMMAND sh -c
    "rm -rf '${dir}' && '${TANGENT_BIN}' eval ${task} --episodes 1 --camera 160x120 -o '${dir}' --no-report && '${TANGENT_BIN}' eval ${task} --episodes 1 --unsafe --camera 160x120 -o '${dir}'"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(eval.${task}_smoke PROPERTIES LABELS "eval;heavy" TIMEOUT 600 PASS_REGULAR_EXPRESSION
    "${task} +filtered .*${task} +unsafe .*wrote .*summary.md")
endforeach()
