# the synthetic renderer (included from tests/CMakeLists.txt: paths are relative to tests/)
tangent_add_test(render_tests
  SOURCES tools/render/render_test.cpp tools/render/geometry_test.cpp tools/render/motion_test.cpp
  LIBS tangent_render)

# the command line: a tiny scene renders; a bad spec fails with file:line:key and leaves nothing
set(RENDER_BIN $<TARGET_FILE:tangent>)
set(RENDER_TESTDATA ${CMAKE_CURRENT_SOURCE_DIR}/tools/render/testdata)
add_test(NAME cli.render_tiny COMMAND sh -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/render_tiny' && '${RENDER_BIN}' render '${RENDER_TESTDATA}/tiny.render.yaml' -o '${CMAKE_CURRENT_BINARY_DIR}/render_tiny' --mask-layout sam2 && '${RENDER_BIN}' validate '${CMAKE_CURRENT_BINARY_DIR}/render_tiny' && test -f '${CMAKE_CURRENT_BINARY_DIR}/render_tiny/cam/masks/001/000001.png'")
set_tests_properties(cli.render_tiny PROPERTIES PASS_REGULAR_EXPRESSION "1 +ball +target +[1-9][0-9]*.*wrote .*render_tiny \\(.*\nok")
add_test(NAME cli.render_bad_spec COMMAND sh -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/render_bad' && '${RENDER_BIN}' render '${RENDER_TESTDATA}/bad_radius.render.yaml' -o '${CMAKE_CURRENT_BINARY_DIR}/render_bad' 2>&1; test $? -eq 1 && test ! -e '${CMAKE_CURRENT_BINARY_DIR}/render_bad'")
set_tests_properties(cli.render_bad_spec PROPERTIES PASS_REGULAR_EXPRESSION
  "^tangent: error: .*bad_radius.render.yaml:11:[0-9]+: objects\\[0\\].radius: .*finite")
add_test(NAME cli.render_exists COMMAND sh -c
  "mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/render_occupied' && touch '${CMAKE_CURRENT_BINARY_DIR}/render_occupied/keep' && '${RENDER_BIN}' render '${RENDER_TESTDATA}/tiny.render.yaml' -o '${CMAKE_CURRENT_BINARY_DIR}/render_occupied' --force 2>&1; test $? -eq 1 && test -f '${CMAKE_CURRENT_BINARY_DIR}/render_occupied/keep'")
set_tests_properties(cli.render_exists PROPERTIES PASS_REGULAR_EXPRESSION "tangent: error: .*refusing to replace")
add_test(NAME cli.render_help COMMAND ${RENDER_BIN} render --help)
set_tests_properties(cli.render_help PROPERTIES PASS_REGULAR_EXPRESSION "Usage: tangent render.*--mask-layout")
