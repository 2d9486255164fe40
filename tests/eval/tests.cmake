# included from tests/CMakeLists.txt when tangent_eval is built (MuJoCo found)
tangent_add_test(eval_tests
  SOURCES eval/air_hockey_test.cpp eval/episode_table_test.cpp eval/mujoco_util_test.cpp eval/plot_test.cpp
    eval/report_test.cpp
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
