#include "tangent/perception/scene_description.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../common/case_name.hpp"
#include "../common/paths.hpp"

#include <Eigen/Geometry>
#include <filesystem>
#include <random>
#include <string>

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
  // the timestamps file: three cameras that are not synchronised
  EXPECT_EQ(r->timestamps_file, "timestamps.csv");
  ASSERT_EQ(r->stamps_s.size(), 2u);
  EXPECT_EQ(r->stamps_s[0], (std::vector<double>{1766221200.0, 1766221200.0041, 1766221199.9987}));
  EXPECT_EQ(r->stamps_s[1][2], 1766221200.032);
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

// two cameras, three frames: the scene the timestamp tests name their rows after
SceneDescription twoCameraScene() {
  SceneDescription s;
  for (const char* name : {"left", "wrist"}) {
    SceneCamera c;
    c.model.name = name;
    c.model.width = 64;
    c.model.height = 48;
    c.model.K << 50, 0, 32, 0, 50, 24, 0, 0, 1;
    s.cameras.push_back(c);
  }
  s.frames = {"000000", "000001", "000002"};
  return s;
}

TEST(SceneTimestamps, RoundTripThroughTheSceneFolder) {
  SceneDescription s = twoCameraScene();
  s.timestamps_file = "timestamps.csv";
  // the wrist camera 3 ms after the left one, 30 Hz, on a Unix clock
  for (int f = 0; f < 3; ++f) s.stamps_s.push_back({1766221200.0 + f / 30.0, 1766221200.003 + f / 30.0});
  const std::string dir = ::testing::TempDir() + "/timestamps_round_trip";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(saveSceneDescription(s, dir + "/scene.yaml").empty());
  const auto back = readSceneDescription(dir);
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->timestamps_file, "timestamps.csv");
  EXPECT_EQ(back->stamps_s, s.stamps_s);  // exactly: shortest round-trip numbers
  // a scene without the key has no stamps, and writes none
  const auto plain = parseSceneDescription(writeSceneDescription(twoCameraScene()), dir + "/scene.yaml");
  ASSERT_TRUE(plain) << plain.message();
  EXPECT_TRUE(plain->stamps_s.empty());
  EXPECT_EQ(writeSceneDescription(twoCameraScene()).find("timestamps"), std::string::npos);
}

TEST(SceneTimestamps, RowsInAnyOrderWithCommentsAndSpaces) {
  const auto stamps = parseTimestamps(
      "# recorded by the ingest script\nframe,camera,stamp_s\r\n000001, wrist ,0.5\n000000,left,0\n\n"
      "000000,wrist,0.01\n000001,left,0.4\n000002,left,0.8\n000002,wrist,0.9\n",
      "t.csv", twoCameraScene());
  ASSERT_TRUE(stamps) << stamps.message();
  EXPECT_EQ(*stamps, (std::vector<std::vector<double>>{{0, 0.01}, {0.4, 0.5}, {0.8, 0.9}}));
}

struct TimestampCase {
  const char* name;
  const char* text;
  int line, column;
  const char* key;
  const char* reason;
};
void PrintTo(const TimestampCase& c, std::ostream* os) { *os << c.name; }
class MalformedTimestamps : public ::testing::TestWithParam<TimestampCase> {};

TEST_P(MalformedTimestamps, ReportLineColumnKeyAndReason) {
  const TimestampCase& c = GetParam();
  const auto r = parseTimestamps(c.text, "t.csv", twoCameraScene());
  ASSERT_FALSE(r) << c.name << " was accepted";
  const Diagnostic& d = r.errors().front();
  EXPECT_EQ(d.file, "t.csv");
  EXPECT_EQ(d.line, c.line) << d.str();
  EXPECT_EQ(d.column, c.column) << d.str();
  EXPECT_EQ(d.key, c.key) << d.str();
  EXPECT_THAT(d.message, HasSubstr(c.reason)) << d.str();
}

#define ROWS_AFTER_0 "000001,left,1\n000001,wrist,1\n000002,left,2\n000002,wrist,2\n"
const TimestampCase kTimestampCases[] = {
    {"empty", "", 1, 1, "", "the header frame,camera,stamp_s"},
    {"bad_header", "frame,cam,t\n", 1, 1, "", "the first row must be the header"},
    {"two_fields", "frame,camera,stamp_s\n000000,left\n", 2, 1, "", "expected 3 fields"},
    {"unknown_camera", "frame,camera,stamp_s\n000000,right,0\n", 2, 8, "camera", "'right' is not one of the scene's cameras"},
    {"unknown_frame", "frame,camera,stamp_s\n7,left,0\n", 2, 1, "frame", "'7' is not in the scene's frames"},
    {"nan", "frame,camera,stamp_s\n000000,left,nan\n", 2, 13, "stamp_s", "'nan' is not a finite number"},
    {"text", "frame,camera,stamp_s\n000000,left,0.5s\n", 2, 13, "stamp_s", "'0.5s' is not a finite number"},
    {"inf", "frame,camera,stamp_s\n000000,left,inf\n", 2, 13, "stamp_s", "not a finite number"},
    {"duplicate", "frame,camera,stamp_s\n000000,left,0\n000000,left,0\n", 3, 1, "", "again (first on line 2)"},
    {"missing", "frame,camera,stamp_s\n000000,left,0\n" ROWS_AFTER_0, 0, 0, "", "no row for frame 000000, camera wrist"},
    {"not_increasing", "frame,camera,stamp_s\n000000,left,1\n000000,wrist,0\n" ROWS_AFTER_0, 4, 1, "stamp_s",
     "camera left: frame 000001 is not after frame 000000"},
};
#undef ROWS_AFTER_0

INSTANTIATE_TEST_SUITE_P(Cases, MalformedTimestamps, ::testing::ValuesIn(kTimestampCases),
                         [](const ::testing::TestParamInfo<TimestampCase>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(SceneTimestamps, TheFileMustBeInsideTheSceneAndReadable) {
  const std::string dir = ::testing::TempDir() + "/timestamps_bad_path";
  std::filesystem::create_directories(dir);
  std::string yaml = writeSceneDescription(twoCameraScene());
  const auto outside = parseSceneDescription(yaml + "timestamps: ../t.csv\n", dir + "/scene.yaml");
  ASSERT_FALSE(outside);
  EXPECT_EQ(outside.errors().front().key, "timestamps");
  EXPECT_THAT(outside.message(), HasSubstr("inside the scene folder"));
  const auto missing = parseSceneDescription(yaml + "timestamps: nowhere.csv\n", dir + "/scene.yaml");
  ASSERT_FALSE(missing);
  EXPECT_THAT(missing.errors().front().file, HasSubstr("nowhere.csv"));
}

TEST(SceneDescription, FolderWithoutSceneYamlIsAnError) {
  const auto r = readSceneDescription(::testing::TempDir());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.errors()[0].file, HasSubstr("scene.yaml"));
}

}  // namespace
}  // namespace tangent::perception
