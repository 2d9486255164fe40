#include "tangent/perception/scene_description.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../common/case_name.hpp"

#include <Eigen/Geometry>
#include <random>

namespace tangent::perception {
namespace {

using ::testing::HasSubstr;

TEST(SceneDescription, ReadsTheSampleWithEveryIntrinsicsSource) {
  const auto r = readSceneDescription(std::string(TANGENT_SOURCE_DIR) + "/data/samples/scene");
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->cameras.size(), 3u);
  EXPECT_EQ(r->cameras[0].model.name, "left");
  EXPECT_EQ(r->cameras[0].model.distortion_model, calib::DistortionModel::kPlumbBob);
  EXPECT_EQ(r->cameras[1].intrinsics_file, "cam_right_opencv.yaml");
  EXPECT_DOUBLE_EQ(r->cameras[1].model.fx(), 912.5);
  EXPECT_DOUBLE_EQ(r->cameras[1].depth_scale_m, 0.0001);
  EXPECT_EQ(r->cameras[1].model.name, "right");  // the scene's name, not the file's
  EXPECT_DOUBLE_EQ(r->cameras[2].model.T_base_camera.translation().z(), 1.5);
  EXPECT_EQ(r->frames, (std::vector<std::string>{"000000", "000001"}));
  EXPECT_EQ(r->role(1), ObjectRole::kTarget);
  EXPECT_EQ(r->role(7), ObjectRole::kIgnore);
  EXPECT_EQ(r->role(99), ObjectRole::kObstacle);  // unknown ids are obstacles
  EXPECT_DOUBLE_EQ(r->findObject(2)->margin_m, 0.01);
}

TEST(SceneDescription, RandomRoundTrip) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    SceneDescription s;
    s.frame = "base";
    const int cams = 1 + static_cast<int>(rng() % 4);
    for (int c = 0; c < cams; ++c) {
      SceneCamera cam;
      cam.model.name = "cam" + std::to_string(c);
      cam.model.width = 320 + static_cast<int>(rng() % 1000);
      cam.model.height = 240 + static_cast<int>(rng() % 700);
      cam.model.K << 500 + 100 * u(rng), 0, 320 + u(rng), 0, 500 + 100 * u(rng), 240 + u(rng), 0, 0, 1;
      if (c % 2) {
        cam.model.distortion_model = calib::DistortionModel::kPlumbBob;
        for (auto& d : cam.model.distortion) d = 0.1 * u(rng);
      } else if (c == 2) {
        cam.model.distortion_model = calib::DistortionModel::kFisheye;
        for (int k = 0; k < 4; ++k) cam.model.distortion[static_cast<std::size_t>(k)] = 0.05 * u(rng);
      }
      cam.depth_scale_m = c % 2 ? 0.001 : 1.0 / 5000;
      cam.model.T_base_camera.linear() =
          Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
      cam.model.T_base_camera.translation() = Eigen::Vector3d(u(rng), u(rng), 1 + u(rng));
      s.cameras.push_back(cam);
    }
    s.frames = {"000000", "17"};
    s.objects = {{1, "apple", ObjectRole::kTarget, 0}, {4, "box", ObjectRole::kObstacle, 0.01},
                 {9, "cloth", ObjectRole::kIgnore, 0}};
    const std::string text = writeSceneDescription(s);
    const auto back = parseSceneDescription(text, "/tmp/scene/scene.yaml");
    ASSERT_TRUE(back.ok()) << back.message() << "\n" << text;
    ASSERT_EQ(back->cameras.size(), s.cameras.size());
    for (std::size_t c = 0; c < s.cameras.size(); ++c) {
      const auto &a = s.cameras[c].model, &b = back->cameras[c].model;
      EXPECT_EQ(a.name, b.name);
      EXPECT_EQ(a.width, b.width);
      EXPECT_EQ(a.K, b.K);
      EXPECT_EQ(a.distortion_model, b.distortion_model);
      EXPECT_EQ(a.distortion, b.distortion);
      EXPECT_EQ(a.T_base_camera.matrix(), b.T_base_camera.matrix());
      EXPECT_EQ(s.cameras[c].depth_scale_m, back->cameras[c].depth_scale_m);
    }
    EXPECT_EQ(back->frames, s.frames);
    ASSERT_EQ(back->objects.size(), 3u);
    EXPECT_EQ(back->objects[1].margin_m, 0.01);
    EXPECT_EQ(back->objects[2].role, ObjectRole::kIgnore);
    EXPECT_EQ(back->root_dir, "/tmp/scene");
    EXPECT_EQ(writeSceneDescription(*back), text);
  }
}

struct Case {
  const char* file;
  int line;
  const char* key;
  const char* reason;
};

// readable test names in failures instead of gtest's byte dump
void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class MalformedScene : public ::testing::TestWithParam<Case> {};

TEST_P(MalformedScene, ReportsLineKeyAndReason) {
  const Case& c = GetParam();
  const std::string path = std::string(TANGENT_TEST_DATA_DIR) + "/perception/testdata/malformed/" + c.file;
  const auto r = readSceneDescription(path);
  ASSERT_FALSE(r.ok()) << c.file << " was accepted";
  const Diagnostic& d = r.errors().front();
  EXPECT_EQ(d.file, path);
  EXPECT_EQ(d.line, c.line) << d.str();
  EXPECT_EQ(d.key, c.key) << d.str();
  EXPECT_THAT(d.message, HasSubstr(c.reason)) << d.str();
}

const Case kCases[] = {
    {"scene_no_cameras.yaml", 4, "cameras", "needs at least one camera"},
    {"scene_K_short.yaml", 8, "cameras[0].K", "expected 9 numbers, got 6"},
    {"scene_K_and_intrinsics.yaml", 9, "cameras[0].intrinsics", "not both"},
    {"scene_T_last_row.yaml", 10, "cameras[0].T_base_camera", "last row must be [0, 0, 0, 1]"},
    {"scene_T_nan.yaml", 10, "cameras[0].T_base_camera[0][3]", "finite"},
    {"scene_depth_scale_zero.yaml", 9, "cameras[0].depth_scale", "must be > 0"},
    {"scene_role_unknown.yaml", 13, "objects[0].role", "unknown role 'obstacel'"},
    {"scene_object_id_zero.yaml", 13, "objects[0].id", "0 is the background"},
    {"scene_duplicate_camera.yaml", 11, "cameras[1].name", "duplicate camera name 'left'"},
    {"scene_missing_intrinsics_file.yaml", 8, "cameras[0].intrinsics", "does_not_exist.yaml:0:0: cannot open file"},
    {"scene_bad_intrinsics_file.yaml", 8, "cameras[0].intrinsics", "bad_ros_camera.yaml:6:9: camera_matrix.data"},
    {"scene_frames_empty.yaml", 11, "frames", "needs at least one frame"},
    {"scene_distortion_unknown.yaml", 9, "cameras[0].distortion.model", "unknown distortion model 'kannala_brandt'"},
    {"scene_distortion_fisheye_five.yaml", 9, "cameras[0].distortion.coeffs", "expected 4 numbers, got 5"},
    {"scene_K_negative_focal.yaml", 8, "cameras[0].K", "focal lengths"},
    {"scene_missing_K.yaml", 5, "cameras[0].K", "missing required key"},
};

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedScene, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return tangent::testing::caseName(param_info.param.file);
                         });

TEST(SceneDescription, FolderWithoutSceneYamlIsAnError) {
  const auto r = readSceneDescription(::testing::TempDir());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.errors()[0].file, HasSubstr("scene.yaml"));
}

}  // namespace
}  // namespace tangent::perception
