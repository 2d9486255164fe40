# perception tests (included from tests/CMakeLists.txt: paths are relative to tests/)
# every tests/perception/*_test.cpp belongs to perception_tests (sources mirror perception/src)
file(GLOB PERCEPTION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/perception/*_test.cpp)
tangent_add_test(perception_tests
  SOURCES ${PERCEPTION_TEST_SOURCES}
  LIBS tangent::perception)

# the bundled scenes end to end: golden constraint sets and accuracy against the renderer's
# ground truth (tests/golden/scenes/*.yaml; regenerate with TANGENT_UPDATE_GOLDEN=1)
tangent_add_test(scene_golden_tests
  SOURCES golden/scene_golden_test.cpp
  LIBS tangent::perception tangent_render)
