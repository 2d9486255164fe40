if(TANGENT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(orocos_kdl REQUIRED)  # kinematics oracle, tests only
  include(GoogleTest)

  # one test executable per module; sources mirror the library sources
  function(tangent_add_test name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main tangent_warnings)
    target_compile_definitions(${name} PRIVATE
      TANGENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      TANGENT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS "${T_LABELS}")
  endfunction()

  tangent_add_test(core_tests
    SOURCES
      core/diagnostic_test.cpp
      core/yaml_reader_test.cpp
      core/yaml_writer_test.cpp
      core/parallel_for_test.cpp
      core/triple_buffer_test.cpp
      core/newest_slot_test.cpp
    LIBS tangent::core)

  tangent_add_test(constraints_tests
    SOURCES
      constraints/constraint_set_test.cpp
      constraints/sphere_cover_test.cpp
      constraints/robot_config_test.cpp
      constraints/malformed_test.cpp
      constraints/robot_model_test.cpp
      constraints/kinematics_test.cpp
      constraints/mesh_test.cpp
      constraints/sphere_fitter_test.cpp
      constraints/atacom_test.cpp
      constraints/rows_test.cpp
      constraints/snapshot_test.cpp
      constraints/robot_link_test.cpp
      constraints/atacom_filter_test.cpp
      constraints/filter_config_test.cpp
      constraints/cartesian_policy_test.cpp
      constraints/policy_runner_test.cpp
      constraints/srdf_test.cpp
    LIBS tangent::constraints tangent::robot_tools urdfdom::urdfdom_model orocos-kdl)

  # the snapshot hand-off on two threads; its own binary so that tools/tsan.sh builds it with
  # ThreadSanitizer from the constraints libraries alone
  tangent_add_test(live_handoff_tests
    SOURCES constraints/live_handoff_test.cpp
    LIBS tangent::constraints)

  tangent_add_test(live_tests
    SOURCES live/tracker_test.cpp live/live_perception_test.cpp live/ingest_test.cpp
    LIBS tangent::live)

  # its own binary: it defines malloc & co. to count every heap allocation (or, under a sanitizer,
  # installs the sanitizer's allocation hook)
  tangent_add_test(constraints_alloc_tests
    SOURCES constraints/kinematics_alloc_test.cpp
    LIBS tangent::constraints)

  # minutes under ASan: labelled heavy, skipped by tools/sanitize.sh, run by the normal suite
  tangent_add_test(heavy_tests
    SOURCES golden/sphere_cover_golden_test.cpp constraints/sphere_fitter_heavy_test.cpp
      constraints/invariance_heavy_test.cpp constraints/semantics_heavy_test.cpp
    LIBS tangent::constraints tangent::robot_tools
    LABELS heavy)

  # areas with their own fragments (included, so paths and helpers stay those of this file)
  include(calib/tests.cmake)
  include(perception/tests.cmake)
  include(tools/render.cmake)

  tangent_add_test(tools_tests
    SOURCES tools/validate_test.cpp tools/view_test.cpp
    LIBS tangent_cli)

  # `tangent eval` (MuJoCo): its pieces and a few closed-loop episodes; eval/tests.cmake has the CLI
  if(TARGET tangent_eval)
    include(eval/tests.cmake)
  endif()

  # the suite's own rules: a test file per source file, no unseeded randomness
  add_test(NAME lint.tests COMMAND bash ${PROJECT_SOURCE_DIR}/tools/lint_tests.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(lint.tests PROPERTIES PASS_REGULAR_EXPRESSION "lint: ok")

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
    ${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml
    ${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3_spheres.yaml
    ${PROJECT_SOURCE_DIR}/data/robots/iiwa14/iiwa14.yaml
    ${PROJECT_SOURCE_DIR}/data/robots/iiwa14/iiwa14_spheres.yaml
    ${PROJECT_SOURCE_DIR}/data/filters/air_hockey_challenge.yaml)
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

  set(FR3_SHARED ${PROJECT_SOURCE_DIR}/../shared/robots/fr3/resources/fr3)
  add_test(NAME cli.robot_info COMMAND ${TANGENT_BIN} robot info ${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml)
  set_tests_properties(cli.robot_info PROPERTIES PASS_REGULAR_EXPRESSION "7 joints.*fr3_joint4 +revolute +-3.0421 +-0.1518")
  add_test(NAME cli.robot_info_urdf COMMAND ${TANGENT_BIN} robot info ${FR3_SHARED}/fr3.urdf
    --package franka_description=${FR3_SHARED} --tip-link fr3_hand_tcp)
  set_tests_properties(cli.robot_info_urdf PROPERTIES PASS_REGULAR_EXPRESSION "fr3_link1 +fr3_link0 +fr3_joint1 +1 coll")
  add_test(NAME cli.robot_fk_json COMMAND ${TANGENT_BIN} robot fk ${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml
    --q "0,0,0,-1.5707963,0,1.5707963,0.785398" --json --spheres ${PROJECT_SOURCE_DIR}/data/samples/spheres_example.yaml)
  # elbow at -90 deg, wrist at +90: TCP at x = a3 + d5 + a6 = 0.5545, z = d1 + d3 - a4 - flange - tcp = 0.5211
  set_tests_properties(cli.robot_fk_json PROPERTIES PASS_REGULAR_EXPRESSION
    "fr3_hand_tcp\", \"position\": .0[.]55449999[0-9]*, [-0-9.e]+, 0[.]5211000.*\"spheres\": ")
  foreach(bad "0,0,0" "0,0,0,0,0,1.5,0" "0,0,x,-1,0,1.5,0" "0,0,nan,-1,0,1.5,0")
    string(MAKE_C_IDENTIFIER "${bad}" id)
    add_test(NAME cli.robot_fk_bad_q_${id} COMMAND sh -c
      "'${TANGENT_BIN}' robot fk '${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml' --q '${bad}' 2>&1; test $? -eq 1")
    set_tests_properties(cli.robot_fk_bad_q_${id} PROPERTIES PASS_REGULAR_EXPRESSION "^tangent: error: --q")
  endforeach()
  add_test(NAME cli.robot_missing COMMAND sh -c "'${TANGENT_BIN}' robot info /no/robot.yaml 2>&1; test $? -eq 1")
  set_tests_properties(cli.robot_missing PROPERTIES PASS_REGULAR_EXPRESSION "^tangent: error: /no/robot.yaml:0:0: cannot open file")

  add_test(NAME cli.spheres COMMAND ${TANGENT_BIN} spheres ${FR3_SHARED}/fr3.urdf
    --package franka_description=${FR3_SHARED} --tip-link fr3_hand_tcp --links fr3_link1,fr3_link2
    --max-spheres 6 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_spheres.yaml --view ${CMAKE_CURRENT_BINARY_DIR}/cli_spheres.ply)
  set_tests_properties(cli.spheres PROPERTIES PASS_REGULAR_EXPRESSION
    "fr3_link1 +[1-5] +[0-9]+ +100.0000%.*robot +[2-6] .*wrote .*cli_spheres.ply")
  add_test(NAME cli.spheres_output_validates COMMAND ${TANGENT_BIN} validate ${CMAKE_CURRENT_BINARY_DIR}/cli_spheres.yaml)
  set_tests_properties(cli.spheres_output_validates PROPERTIES DEPENDS cli.spheres PASS_REGULAR_EXPRESSION "^ok")
  add_test(NAME cli.spheres_missing_meshes COMMAND sh -c
    "'${TANGENT_BIN}' spheres '${FR3_SHARED}/fr3.urdf' --tip-link fr3_hand_tcp --links fr3_link1 -o '${CMAKE_CURRENT_BINARY_DIR}/never.yaml' 2>&1; test $? -eq 1 && test ! -e '${CMAKE_CURRENT_BINARY_DIR}/never.yaml'")
  set_tests_properties(cli.spheres_missing_meshes PROPERTIES PASS_REGULAR_EXPRESSION
    "tangent: error: package://franka_description/meshes/robot_arms/fr3/collision/link1.stl:0:0: link fr3_link1: mesh file not found")
  add_test(NAME cli.spheres_glb COMMAND sh -c
    "'${TANGENT_BIN}' spheres '${FR3_SHARED}/fr3.urdf' --package franka_description=${FR3_SHARED} --tip-link fr3_hand_tcp --links fr3_link3 --max-spheres 3 -o '${CMAKE_CURRENT_BINARY_DIR}/g.yaml' --view '${CMAKE_CURRENT_BINARY_DIR}/g.glb' && head -c 4 '${CMAKE_CURRENT_BINARY_DIR}/g.glb'")
  set_tests_properties(cli.spheres_glb PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*g.glb.*glTF")
  add_test(NAME cli.spheres_bad_view COMMAND sh -c
    "'${TANGENT_BIN}' spheres '${FR3_SHARED}/fr3.urdf' --package franka_description=${FR3_SHARED} --tip-link fr3_hand_tcp --links fr3_link1 -o '${CMAKE_CURRENT_BINARY_DIR}/v.yaml' --view x.obj 2>&1; test $? -eq 1")
  set_tests_properties(cli.spheres_bad_view PROPERTIES PASS_REGULAR_EXPRESSION "tangent: error: .*--view")

  # filter replay: the README's two examples, filtered safe and unfiltered violating
  set(FR3_REPLAY --robot ${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml
    --constraints ${PROJECT_SOURCE_DIR}/data/replay/fr3_tabletop.yaml --config ${PROJECT_SOURCE_DIR}/data/filters/pick_fr3.yaml
    --q0 "0,-0.785,0,-2.356,0,1.571,0.785")
  set(IIWA_REPLAY --robot ${PROJECT_SOURCE_DIR}/data/robots/iiwa14/iiwa14.yaml
    --constraints ${PROJECT_SOURCE_DIR}/data/replay/air_hockey.yaml --config ${PROJECT_SOURCE_DIR}/data/filters/air_hockey_iiwa14.yaml
    --q0 "0.3291,1.416,0.5264,-0.5442,-0.7982,0.6595,-0.2795" --actions ${PROJECT_SOURCE_DIR}/data/replay/iiwa14_strikes.csv)
  add_test(NAME cli.replay_fr3 COMMAND ${TANGENT_BIN} filter replay ${FR3_REPLAY}
    --actions ${PROJECT_SOURCE_DIR}/data/replay/fr3_into_table.csv -o ${CMAKE_CURRENT_BINARY_DIR}/replay_fr3.csv)
  add_test(NAME cli.replay_fr3_unsafe COMMAND ${TANGENT_BIN} filter replay ${FR3_REPLAY} --unsafe
    --actions ${PROJECT_SOURCE_DIR}/data/replay/fr3_into_table.csv -o ${CMAKE_CURRENT_BINARY_DIR}/replay_fr3_unsafe.csv)
  set_tests_properties(cli.replay_fr3_unsafe PROPERTIES PASS_REGULAR_EXPRESSION "violating steps \\(k > 0\\): [1-9]")
  add_test(NAME cli.replay_iiwa14 COMMAND ${TANGENT_BIN} filter replay ${IIWA_REPLAY} -o ${CMAKE_CURRENT_BINARY_DIR}/replay_iiwa.csv)
  set_tests_properties(cli.replay_iiwa14 PROPERTIES PASS_REGULAR_EXPRESSION "violating steps \\(k > 0\\): 0\n")
  add_test(NAME cli.replay_iiwa14_1kHz COMMAND ${TANGENT_BIN} filter replay ${IIWA_REPLAY} --rate 1000 -o ${CMAKE_CURRENT_BINARY_DIR}/replay_iiwa_1k.csv)
  set_tests_properties(cli.replay_iiwa14_1kHz PROPERTIES PASS_REGULAR_EXPRESSION "at 1000 Hz.*violating steps \\(k > 0\\): 0\n")
  add_test(NAME cli.replay_iiwa14_unsafe COMMAND ${TANGENT_BIN} filter replay ${IIWA_REPLAY} --unsafe -o ${CMAKE_CURRENT_BINARY_DIR}/replay_iiwa_unsafe.csv)
  set_tests_properties(cli.replay_iiwa14_unsafe PROPERTIES PASS_REGULAR_EXPRESSION "violating steps \\(k > 0\\): [1-9]")
  # the policy runner: 15 Hz chunks of 10 with 8 executed, linearly interpolated, at 60 Hz and 1 kHz
  add_test(NAME cli.replay_fr3_chunks COMMAND ${TANGENT_BIN} filter replay ${FR3_REPLAY} --policy-rate 15 --chunk 10
    --execute 8 --interpolate linear --actions ${PROJECT_SOURCE_DIR}/data/replay/fr3_into_table.csv -o ${CMAKE_CURRENT_BINARY_DIR}/replay_fr3_chunks.csv)
  set_tests_properties(cli.replay_fr3_chunks PROPERTIES PASS_REGULAR_EXPRESSION
    "policy: 15 Hz, 12 chunks of 10 \\(8 executed\\), linear\nsteps: 360\n.*violating steps \\(k > 0\\): 0\n")
  add_test(NAME cli.replay_fr3_chunks_1kHz COMMAND ${TANGENT_BIN} filter replay ${FR3_REPLAY} --policy-rate 15 --chunk 10
    --execute 8 --rate 1000 --actions ${PROJECT_SOURCE_DIR}/data/replay/fr3_into_table.csv -o ${CMAKE_CURRENT_BINARY_DIR}/replay_fr3_chunks_1k.csv)
  set_tests_properties(cli.replay_fr3_chunks_1kHz PROPERTIES PASS_REGULAR_EXPRESSION
    "at 1000 Hz\npolicy: 15 Hz, 12 chunks of 10 \\(8 executed\\), zoh\nsteps: 6000\n.*violating steps \\(k > 0\\): 0\n")
  # the summary names the rows touched most often (the FR3 pushes its hand into the table)
  set_tests_properties(cli.replay_fr3 PROPERTIES PASS_REGULAR_EXPRESSION
    "steps: 357.*violating steps \\(k > 0\\): 0\n.*touching rows: [1-9][0-9]* of 747\n  [0-9]+ steps  [a-z_]+ .*plane table: fr3_hand sphere")
  # self-collision pairs from the real FR3 SRDF (tests/constraints/testdata/pick_fr3_srdf.yaml)
  add_test(NAME cli.replay_fr3_srdf COMMAND ${TANGENT_BIN} filter replay --robot ${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml
    --constraints ${PROJECT_SOURCE_DIR}/data/replay/fr3_tabletop.yaml --config ${CMAKE_CURRENT_SOURCE_DIR}/constraints/testdata/pick_fr3_srdf.yaml
    --q0 "0,-0.785,0,-2.356,0,1.571,0.785" --actions ${PROJECT_SOURCE_DIR}/data/replay/fr3_into_table.csv -o ${CMAKE_CURRENT_BINARY_DIR}/replay_fr3_srdf.csv)
  # the 327 joint, workspace, plane and box rows as before, plus 590 sphere pairs of the 20 link pairs
  set_tests_properties(cli.replay_fr3_srdf PROPERTIES PASS_REGULAR_EXPRESSION
    "violating steps \\(k > 0\\): 0\n.*touching rows: [0-9]+ of 917\n")
  string(REPLACE ";" " " FR3_REPLAY_SH "${FR3_REPLAY}")
  add_test(NAME cli.replay_bad_execute COMMAND sh -c
    "'${TANGENT_BIN}' filter replay ${FR3_REPLAY_SH} --chunk 4 --execute 6 --actions '${PROJECT_SOURCE_DIR}/data/replay/fr3_into_table.csv' -o '${CMAKE_CURRENT_BINARY_DIR}/bad_execute.csv' 2>&1; test $? -eq 1 && test ! -e '${CMAKE_CURRENT_BINARY_DIR}/bad_execute.csv'")
  set_tests_properties(cli.replay_bad_execute PROPERTIES PASS_REGULAR_EXPRESSION "tangent: error: --execute 6 is more than the chunk of 4")
  foreach(bad columns:3:expected\ 8\ columns number:3:column\ 4 nan:3:not\ finite unsorted:4:is\ not\ after header:1:header\ has\ 2)
    string(REPLACE ":" ";" parts "${bad}")
    list(GET parts 0 name)
    list(GET parts 1 line)
    list(GET parts 2 reason)
    add_test(NAME cli.replay_bad_${name} COMMAND sh -c
      "'${TANGENT_BIN}' filter replay ${FR3_REPLAY_SH} --actions '${CMAKE_CURRENT_SOURCE_DIR}/tools/testdata/bad_${name}.csv' -o '${CMAKE_CURRENT_BINARY_DIR}/bad_${name}.out' 2>&1; test $? -eq 1 && test ! -e '${CMAKE_CURRENT_BINARY_DIR}/bad_${name}.out'")
    set_tests_properties(cli.replay_bad_${name} PROPERTIES PASS_REGULAR_EXPRESSION "tangent: error: .*bad_${name}.csv:${line}:0: .*${reason}")
  endforeach()
  # the replay CSV: the original columns in place, then the step's scaling and collapse report
  # (scale, its two factors, touching rows, sigma_max(B_q), sigma_min of the touching rows' H)
  set(REPLAY_CSV_HEADER "t,q_0,q_1,q_2,q_3,q_4,q_5,q_6,a_0,a_1,a_2,a_3,a_4,a_5,a_6,dq_0,dq_1,dq_2,dq_3,dq_4,dq_5,dq_6,k_max,status,scale,saturation_scale,guard_scale,touching,bq_sigma_max,touching_sigma_min")
  add_test(NAME cli.filter_replay_csv COMMAND sh -c
    "'${TANGENT_BIN}' filter replay ${FR3_REPLAY_SH} --actions '${PROJECT_SOURCE_DIR}/data/replay/fr3_into_table.csv' -o '${CMAKE_CURRENT_BINARY_DIR}/filter_replay_csv.csv' > /dev/null && head -1 '${CMAKE_CURRENT_BINARY_DIR}/filter_replay_csv.csv' && grep -m1 ',scaled,0[.]' '${CMAKE_CURRENT_BINARY_DIR}/filter_replay_csv.csv'")
  # a scaled step reports a scale below 1 with the factor that caused it; sigma columns are numbers or inf
  set_tests_properties(cli.filter_replay_csv PROPERTIES PASS_REGULAR_EXPRESSION
    "^${REPLAY_CSV_HEADER}\n[-0-9.e,]+,scaled,0[.][0-9]+,(1|0[.][0-9]+),(1|0[.][0-9]+),[0-9]+,[0-9.e-]+,([0-9.e-]+|inf)\n$")
  add_test(NAME cli.filter_replay_csv_unsafe COMMAND sh -c
    "'${TANGENT_BIN}' filter replay ${FR3_REPLAY_SH} --unsafe --actions '${PROJECT_SOURCE_DIR}/data/replay/fr3_into_table.csv' -o '${CMAKE_CURRENT_BINARY_DIR}/filter_replay_csv_unsafe.csv' > /dev/null && head -1 '${CMAKE_CURRENT_BINARY_DIR}/filter_replay_csv_unsafe.csv' && grep -c ',ok,1,1,1,' '${CMAKE_CURRENT_BINARY_DIR}/filter_replay_csv_unsafe.csv'")
  # unfiltered: nothing was scaled on any of the 357 steps
  set_tests_properties(cli.filter_replay_csv_unsafe PROPERTIES PASS_REGULAR_EXPRESSION "^${REPLAY_CSV_HEADER}\n357\n$")
  # live mode on the rendered moving scene (tangent live --replay): the arm holds still while a box
  # slides at 0.3 m/s into it; the filter, fed by live perception, keeps the true box (ground truth)
  # clear, and the same run without tracking (no velocities, no drift) comes at least 1 cm closer
  set(LIVE_DEMO --replay ${PROJECT_SOURCE_DIR}/data/scenes/moving_box --robot ${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml
    --config ${PROJECT_SOURCE_DIR}/data/filters/pick_fr3.yaml --q0 "0.05,0.75,0,-1.75,0,2.5,0.785"
    --actions ${PROJECT_SOURCE_DIR}/data/replay/fr3_hold.csv)
  string(REPLACE ";" " " LIVE_DEMO_SH "${LIVE_DEMO}")
  string(REPLACE "--q0 0.05" "--q0 '0.05" LIVE_DEMO_SH "${LIVE_DEMO_SH}")
  string(REPLACE "0.785 " "0.785' " LIVE_DEMO_SH "${LIVE_DEMO_SH}")
  add_test(NAME cli.live_tracking_beats_no_tracking COMMAND sh -c
    "a=$('${TANGENT_BIN}' live ${LIVE_DEMO_SH} -o '${CMAKE_CURRENT_BINARY_DIR}/live_tracked.csv' 2>/dev/null | sed -n 's/^true clearance.*worst \\([-0-9.e]*\\) m.*/\\1/p'); \
     b=$('${TANGENT_BIN}' live ${LIVE_DEMO_SH} --no-tracking -o '${CMAKE_CURRENT_BINARY_DIR}/live_untracked.csv' 2>/dev/null | sed -n 's/^true clearance.*worst \\([-0-9.e]*\\) m.*/\\1/p'); \
     echo \"tracked $a untracked $b\"; awk -v a=\"$a\" -v b=\"$b\" 'BEGIN { exit !(a != \"\" && b != \"\" && a >= -0.001 && b < a - 0.01) }'")
  set_tests_properties(cli.live_tracking_beats_no_tracking PROPERTIES PASS_REGULAR_EXPRESSION "^tracked [0-9.]+ untracked [-0-9.]+\n$")
  # the replay CSV gains the snapshot columns; the first steps brake (no snapshot yet), then it runs
  add_test(NAME cli.live_csv COMMAND sh -c
    "'${TANGENT_BIN}' live ${LIVE_DEMO_SH} -o '${CMAKE_CURRENT_BINARY_DIR}/live_csv.csv' > /dev/null 2>&1 && head -1 '${CMAKE_CURRENT_BINARY_DIR}/live_csv.csv' && sed -n 2p '${CMAKE_CURRENT_BINARY_DIR}/live_csv.csv' | cut -d, -f23-")
  set_tests_properties(cli.live_csv PROPERTIES PASS_REGULAR_EXPRESSION
    "^${REPLAY_CSV_HEADER},perception_age_s,perception_inflation_m,snapshot,true_clearance_m\n[-0-9.e]+,stale,[^\n]*,inf,0,-1,[0-9.e]+\n$")
  # the same on three threads against the wall clock: it runs and reports its control timing and
  # clearance; the clearance itself is checked by the virtual-clock run above, because on the wall
  # clock it depends on how fast this machine perceives (a sanitizer build is 5x slower)
  add_test(NAME cli.live_realtime COMMAND ${TANGENT_BIN} live ${LIVE_DEMO} --realtime -o ${CMAKE_CURRENT_BINARY_DIR}/live_rt.csv)
  set_tests_properties(cli.live_realtime PROPERTIES PASS_REGULAR_EXPRESSION
    "on the wall clock.*perception: [0-9]+ snapshots published.*control: hand-off \\+ step [0-9]+ us median.*status: [^\n]*ok=[0-9]+.*true clearance \\(ground_truth.yaml\\): worst -?[0-9.]+ m")
  # the same scene pushed over the ingest socket by the reference sender (Python, numpy only): every
  # frame set arrives whole; how many perception publishes depends on its speed (it skips to the
  # newest when it falls behind, as under the sanitizers), so only the count of received sets is exact
  add_test(NAME cli.live_ingest COMMAND sh -c
    "sock=unix://${CMAKE_CURRENT_BINARY_DIR}/live_ingest.sock; out='${CMAKE_CURRENT_BINARY_DIR}/live_ingest.out'; \
     '${TANGENT_BIN}' live --ingest \"$sock\" --scene '${PROJECT_SOURCE_DIR}/data/scenes/moving_box' --robot '${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml' \
       --config '${PROJECT_SOURCE_DIR}/data/filters/pick_fr3.yaml' --q0 0.05,0.75,0,-1.75,0,2.5,0.785 --actions '${PROJECT_SOURCE_DIR}/data/replay/fr3_hold.csv' \
       --duration 4 --wait 60 -o '${CMAKE_CURRENT_BINARY_DIR}/live_ingest.csv' > \"$out\" 2>&1 & pid=$!; \
     /usr/bin/python3 '${PROJECT_SOURCE_DIR}/tools/python/tangent_send.py' '${PROJECT_SOURCE_DIR}/data/scenes/moving_box' --to \"$sock\" \
       --realtime --stamp-now --connect-timeout 60 > /dev/null; wait $pid; rc=$?; cat \"$out\"; exit $rc")
  set_tests_properties(cli.live_ingest PROPERTIES PASS_REGULAR_EXPRESSION
    "ingest: 1 connections, 18 frame sets, 0 refused, 0 cut off, 0 closed for a bad header.*perception: [0-9]+ snapshots published.*status: [^\n]*ok=")
  # a robot process on the robot link (tools/python/tangent_robot.py, a simulated FR3 at 500 Hz holding
  # still) while the replay's box slides into it: every request answered, the true box kept clear
  add_test(NAME cli.live_serve COMMAND sh -c
    "out='${CMAKE_CURRENT_BINARY_DIR}/live_serve.out'; \
     '${TANGENT_BIN}' live --replay '${PROJECT_SOURCE_DIR}/data/scenes/moving_box' --realtime --serve udp://127.0.0.1:47611 \
       --robot '${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml' --config '${PROJECT_SOURCE_DIR}/data/filters/pick_fr3.yaml' \
       --duration 2.5 -o '${CMAKE_CURRENT_BINARY_DIR}/live_serve.csv' > \"$out\" 2>&1 & pid=$!; \
     /usr/bin/python3 '${PROJECT_SOURCE_DIR}/tools/python/tangent_robot.py' --to udp://127.0.0.1:47611 \
       --q0 0.05,0.75,0,-1.75,0,2.5,0.785 --rate 500 --duration 1.3 --connect-timeout 60; wait $pid; rc=$?; cat \"$out\"; exit $rc")
  set_tests_properties(cli.live_serve PROPERTIES PASS_REGULAR_EXPRESSION
    "^[0-9]+ replies, 0 timeouts; status [^\n]*ok=[0-9]+[^\n]*round trip p50 [0-9]+ us.*robot link: [0-9]+ requests answered, 0 malformed.*true clearance \\(ground_truth.yaml\\): worst -?[0-9.]+ m")
  # the reference sender's own tests (its PNG decoder, the message layout, the command line)
  add_test(NAME python.tangent_send COMMAND /usr/bin/python3 -B -m unittest test_tangent_send test_tangent_robot
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.tangent_send PROPERTIES TIMEOUT 300)
  # the Python module (python/README.md): its bindings and stubs, and the examples end to end
  if(TANGENT_PYTHON_BUILT)
    set(python_env TANGENT_PYTHONPATH=${PROJECT_BINARY_DIR}/python TANGENT_BIN=$<TARGET_FILE:tangent> PYTHONDONTWRITEBYTECODE=1)
    add_test(NAME python.bindings COMMAND ${TANGENT_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
      test_bindings.py test_stubs.py WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    add_test(NAME python.examples COMMAND ${TANGENT_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
      test_examples.py test_lerobot_safety_step.py test_openpi_droid_loop.py WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.bindings python.examples PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 600 LABELS python)
  endif()
  # a static scene has no capture times: refused with a line that says so
  add_test(NAME cli.live_needs_timestamps COMMAND sh -c
    "'${TANGENT_BIN}' live --replay '${PROJECT_SOURCE_DIR}/data/scenes/tabletop_small' --robot '${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml' --q0 0,0,0,-1.5,0,1.5,0 --actions '${PROJECT_SOURCE_DIR}/data/replay/fr3_hold.csv' -o '${CMAKE_CURRENT_BINARY_DIR}/never_live.csv' 2>&1; test $? -eq 1 && test ! -e '${CMAKE_CURRENT_BINARY_DIR}/never_live.csv'")
  set_tests_properties(cli.live_needs_timestamps PROPERTIES PASS_REGULAR_EXPRESSION "tangent: error: .*tabletop_small: the scene has no timestamps")
  add_test(NAME cli.validate_filter_presets COMMAND ${TANGENT_BIN} validate ${PROJECT_SOURCE_DIR}/data/filters/pick_fr3.yaml
    ${PROJECT_SOURCE_DIR}/data/filters/air_hockey_iiwa14.yaml ${PROJECT_SOURCE_DIR}/data/replay/fr3_tabletop.yaml
    ${PROJECT_SOURCE_DIR}/data/replay/air_hockey.yaml)
  set_tests_properties(cli.validate_filter_presets PROPERTIES PASS_REGULAR_EXPRESSION "^ok")

  # NaN and out-of-range numbers on the command line are refused before any work
  foreach(flag "--tolerance;nan" "--max-edge;inf" "--tolerance;-1")
    list(GET flag 0 name)
    list(GET flag 1 value)
    string(MAKE_C_IDENTIFIER "${name}_${value}" id)
    add_test(NAME cli.spheres_bad_number_${id} COMMAND ${TANGENT_BIN} spheres ${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml
      -o ${CMAKE_CURRENT_BINARY_DIR}/never_${id}.yaml ${name} ${value})
    set_tests_properties(cli.spheres_bad_number_${id} PROPERTIES WILL_FAIL TRUE)
  endforeach()
  add_test(NAME cli.replay_rate_nan COMMAND sh -c
    "'${TANGENT_BIN}' filter replay ${FR3_REPLAY_SH} --actions '${PROJECT_SOURCE_DIR}/data/replay/fr3_into_table.csv' -o '${CMAKE_CURRENT_BINARY_DIR}/nan_rate.csv' --rate nan 2>&1; test $? -ne 0 && test ! -e '${CMAKE_CURRENT_BINARY_DIR}/nan_rate.csv'")
  set_tests_properties(cli.replay_rate_nan PROPERTIES PASS_REGULAR_EXPRESSION "not a finite number")

  # the pages of `tangent view` in a real browser (Debian's chromium through puppeteer-core): the
  # bundled scene, the FR3's sphere cover and the FR3 replay, against tests/view/references
  find_program(TANGENT_NODE NAMES node nodejs)
  find_program(TANGENT_CHROMIUM NAMES chromium chromium-browser)
  set(view_dir ${CMAKE_CURRENT_BINARY_DIR}/view)
  add_test(NAME view.browser COMMAND sh -c "set -e; mkdir -p '${view_dir}'; \
    '${TANGENT_BIN}' view scene '${PROJECT_SOURCE_DIR}/data/scenes/tabletop_3cam' -o '${view_dir}/scene.html'; \
    '${TANGENT_BIN}' view robot '${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml' --q 0,-0.785,0,-2.356,0,1.571,0.785 -o '${view_dir}/robot.html'; \
    '${TANGENT_BIN}' filter replay ${FR3_REPLAY_SH} --actions '${PROJECT_SOURCE_DIR}/data/replay/fr3_into_table.csv' -o '${view_dir}/fr3.csv' > /dev/null; \
    '${TANGENT_BIN}' view replay '${view_dir}/fr3.csv' --robot '${PROJECT_SOURCE_DIR}/data/robots/fr3/fr3.yaml' \
      --constraints '${PROJECT_SOURCE_DIR}/data/replay/fr3_tabletop.yaml' --config '${PROJECT_SOURCE_DIR}/data/filters/pick_fr3.yaml' -o '${view_dir}/replay.html'; \
    '${TANGENT_NODE}' '${CMAKE_CURRENT_SOURCE_DIR}/view/browser_test.mjs' --npm '${TANGENT_NPM_DIR}' --chromium '${TANGENT_CHROMIUM}' \
      --pages '${view_dir}' --references '${CMAKE_CURRENT_SOURCE_DIR}/view/references' --out '${view_dir}/shots' \
      --expect-objects apple,cereal_box,tea_box,can,book,mug,bottle")
  set_tests_properties(view.browser PROPERTIES TIMEOUT 300 LABELS view PASS_REGULAR_EXPRESSION "all checks passed")

  # the installed package builds a consumer with find_package(tangent)
  add_test(NAME install.consumer COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
    -DPYTHON_EXECUTABLE=$<$<BOOL:${TANGENT_PYTHON_BUILT}>:${TANGENT_PYTHON_EXECUTABLE}>
    -DPYTHON_INSTALL_DIR=${TANGENT_PYTHON_INSTALL_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)
  set_tests_properties(install.consumer PROPERTIES TIMEOUT 900 LABELS install)
endif()

if(TANGENT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(TANGENT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
