#include "tangent/perception/bop.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../common/case_name.hpp"
#include "image_files.hpp"
#include "tangent/perception/images.hpp"

namespace tangent::perception {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using tangent::testing::PngSpec;
using tangent::testing::writeGreyPng;
using tangent::testing::writePng;

constexpr int kW = 64, kH = 48;
const double kPi = std::acos(-1.0);

std::string committedScene() { return std::string(TANGENT_TEST_DATA_DIR) + "/perception/testdata/bop/000001"; }

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// `text` with the one occurrence of `from` replaced (a test edit that misses is a broken test)
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "edit target not found: " << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "edit target not unique: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct Rect {
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1)
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

// the visible masks of the committed scene: image 0 = {obj 5, obj 12}, image 1 = {obj 12, obj 5}
const Rect kImage0Obj5{10, 5, 20, 15}, kImage0Obj12{30, 20, 40, 30};
const Rect kImage1Obj12{0, 0, 8, 8}, kImage1Obj5{50, 40, 60, 48};

std::vector<std::uint16_t> binary(const Rect& r, std::uint16_t on) {
  std::vector<std::uint16_t> v(kW * kH, 0);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (r.contains(x, y)) v[y * kW + x] = on;
  return v;
}

std::uint16_t depth0(int x, int y) { return static_cast<std::uint16_t>(1000 + x + 64 * y); }
std::uint16_t depth1(int x, int y) { return static_cast<std::uint16_t>(10000 + x + 64 * y); }

// The committed JSON plus images written here: depth 0 as a PNG, depth 1 as a uint16 TIFF,
// masks as 0/255, 0/1 and 1-bit binaries, colour for image 0 and grey for image 1.
std::string makeScene() {
  const std::string dir =
      tangent::testing::freshDir(std::string("bop_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::copy_file(committedScene() + "/scene_camera.json", dir + "/scene_camera.json");
  fs::copy_file(committedScene() + "/scene_gt.json", dir + "/scene_gt.json");
  std::vector<std::uint16_t> d0(kW * kH), d1(kW * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      d0[y * kW + x] = depth0(x, y);
      d1[y * kW + x] = depth1(x, y);
    }
  writeGreyPng(dir + "/depth/000000.png", kW, kH, 16, d0);
  tangent::testing::writeTiff(dir + "/depth/000001.tif", kW, kH, 1, 16, 1, d1.data());
  writeGreyPng(dir + "/mask_visib/000000_000000.png", kW, kH, 8, binary(kImage0Obj5, 255));
  writeGreyPng(dir + "/mask_visib/000000_000001.png", kW, kH, 8, binary(kImage0Obj12, 1));
  writeGreyPng(dir + "/mask_visib/000001_000000.png", kW, kH, 1, binary(kImage1Obj12, 1));
  writeGreyPng(dir + "/mask_visib/000001_000001.png", kW, kH, 8, binary(kImage1Obj5, 255));
  PngSpec rgb;
  rgb.width = kW;
  rgb.height = kH;
  rgb.color_type = PNG_COLOR_TYPE_RGB;
  rgb.samples.assign(kW * kH * 3, 0);
  for (std::size_t i = 0; i < rgb.samples.size(); ++i) rgb.samples[i] = static_cast<std::uint16_t>(i % 251);
  writePng(dir + "/rgb/000000.png", rgb);
  writeGreyPng(dir + "/gray/000001.png", kW, kH, 8, std::vector<std::uint16_t>(kW * kH, 77));
  return dir;
}

TEST(Bop, ReadsCamerasPosesAndObjects) {
  const std::string dir = makeScene();
  const auto s = readBopScene(dir, {0, 1});
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(s->frame, "world");
  EXPECT_EQ(s->frames, std::vector<std::string>{kBopFrame});
  EXPECT_EQ(s->root_dir, dir);
  ASSERT_EQ(s->cameras.size(), 2u);
  const SceneCamera &c0 = s->cameras[0], &c1 = s->cameras[1];
  EXPECT_EQ(c0.model.name, "im000000");
  EXPECT_EQ(c1.model.name, "im000001");
  EXPECT_EQ(c0.layout, ImageLayout::kBop);
  EXPECT_EQ(c1.bop_image_id, 1);
  EXPECT_EQ(c0.model.width, kW);  // from the depth images
  EXPECT_EQ(c1.model.height, kH);
  EXPECT_EQ(c1.model.fx(), 60.0);
  EXPECT_EQ(c1.model.fy(), 61.0);
  EXPECT_EQ(c1.model.cx(), 32.0);
  EXPECT_EQ(c1.model.cy(), 24.0);
  EXPECT_DOUBLE_EQ(c0.depth_scale_m, 0.001);   // depth_scale 1.0 (mm per unit)
  EXPECT_DOUBLE_EQ(c1.depth_scale_m, 0.0001);  // depth_scale 0.1
  EXPECT_TRUE(c0.model.T_base_camera.isApprox(Eigen::Isometry3d::Identity(), 1e-12));

  // image 1: R_w2c is a 30 degree turn about z printed to 7 digits, t_w2c = (100, -200, 1500) mm;
  // T_world_camera = (R^T, -R^T t), re-orthonormalised
  const Eigen::Matrix3d R = c1.model.T_base_camera.linear();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  const Eigen::Matrix3d R_expected = Eigen::AngleAxisd(-kPi / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(R.isApprox(R_expected, 1e-7)) << R;
  const double c = std::cos(kPi / 6), sn = std::sin(kPi / 6);
  const Eigen::Vector3d t_expected(-(c * 0.1 + sn * -0.2), -(-sn * 0.1 + c * -0.2), -1.5);
  EXPECT_TRUE(c1.model.T_base_camera.translation().isApprox(t_expected, 1e-7))
      << c1.model.T_base_camera.translation().transpose();

  // obj ids are unique per image: they are the mask ids
  EXPECT_EQ(c0.bop_instance_ids, (std::vector<std::uint32_t>{5, 12}));
  EXPECT_EQ(c1.bop_instance_ids, (std::vector<std::uint32_t>{12, 5}));
  ASSERT_EQ(s->objects.size(), 2u);
  EXPECT_EQ(s->objects[0].id, 5);
  EXPECT_EQ(s->objects[0].name, "obj_000005");
  EXPECT_EQ(s->objects[1].name, "obj_000012");
  EXPECT_EQ(s->role(12), ObjectRole::kObstacle);
}

TEST(Bop, LoadViewMapsEveryInstanceToItsObject) {
  const std::string dir = makeScene();
  const auto s = readBopScene(dir, {0, 1});
  ASSERT_TRUE(s.ok()) << s.message();

  const auto v0 = loadView(*s, 0, kBopFrame);
  ASSERT_TRUE(v0.ok()) << v0.message();
  const auto v1 = loadView(*s, 1, kBopFrame);
  ASSERT_TRUE(v1.ok()) << v1.message();
  EXPECT_EQ(v1->depth_path, dir + "/depth/000001.tif");
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      EXPECT_NEAR(v0->depth.at(x, y), depth0(x, y) * 1e-3, 1e-6);
      EXPECT_NEAR(v1->depth.at(x, y), depth1(x, y) * 1e-4, 1e-6);
      EXPECT_EQ(v0->mask.at(x, y), kImage0Obj5.contains(x, y) ? 5u : kImage0Obj12.contains(x, y) ? 12u : 0u);
      EXPECT_EQ(v1->mask.at(x, y), kImage1Obj5.contains(x, y) ? 5u : kImage1Obj12.contains(x, y) ? 12u : 0u);
    }
  }
  ASSERT_TRUE(v0->rgb.has_value());
  EXPECT_EQ(v0->rgb->rgb[3 * 70 + 1], (3 * 70 + 1) % 251);
  ASSERT_TRUE(v1->rgb.has_value());  // from gray/
  EXPECT_EQ(v1->rgb_path, dir + "/gray/000001.png");
  EXPECT_EQ(v1->rgb->rgb[5], 77);
  EXPECT_EQ(v0->mask_files.size(), 2u);
}

TEST(Bop, SingleImageWithoutPosesUsesItsOwnFrame) {
  const std::string dir = makeScene();
  const std::string text = readText(dir + "/scene_camera.json");
  writeText(dir + "/scene_camera.json",
            edited(text, R"(, "cam_R_w2c": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0], "cam_t_w2c": [0.0, 0.0, 0.0])", ""));
  const auto s = readBopScene(dir, {0});
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(s->frame, "im000000");
  ASSERT_EQ(s->cameras.size(), 1u);
  EXPECT_TRUE(s->cameras[0].model.T_base_camera.isApprox(Eigen::Isometry3d::Identity(), 0.0));
}

TEST(Bop, RepeatedObjectsGetStableInstanceIds) {
  const std::string dir = makeScene();
  // image 0 holds object 5 twice: every instance is then obj_id * 1000 + n
  writeText(dir + "/scene_gt.json", edited(readText(dir + "/scene_gt.json"), R"("obj_id": 12}],)",
                                           R"("obj_id": 12}, {"obj_id": 5}],)"));
  const Rect second5{0, 40, 4, 48};
  writeGreyPng(dir + "/mask_visib/000000_000002.png", kW, kH, 8, binary(second5, 255));
  const auto s = readBopScene(dir, {0, 1});
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(s->cameras[0].bop_instance_ids, (std::vector<std::uint32_t>{5001, 12001, 5002}));
  EXPECT_EQ(s->cameras[1].bop_instance_ids, (std::vector<std::uint32_t>{12001, 5001}));
  ASSERT_EQ(s->objects.size(), 3u);
  EXPECT_EQ(s->objects[0].id, 5001);
  EXPECT_EQ(s->objects[0].name, "obj_000005_1");
  EXPECT_EQ(s->objects[1].name, "obj_000005_2");
  EXPECT_EQ(s->objects[2].name, "obj_000012_1");
  const auto v = loadView(*s, 0, kBopFrame);
  ASSERT_TRUE(v.ok()) << v.message();
  EXPECT_EQ(v->mask.at(1, 41), 5002u);
  EXPECT_EQ(v->mask.at(12, 7), 5001u);
  EXPECT_EQ(v->mask.at(35, 25), 12001u);
}

TEST(Bop, ImageIdListMustBeNonEmptyAndUnique) {
  const std::string dir = makeScene();
  const auto empty = readBopScene(dir, {});
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.errors()[0].file, dir);
  EXPECT_THAT(empty.errors()[0].message, HasSubstr("no image ids given"));
  const auto bad = readBopScene(dir, {1, -2, 1});
  ASSERT_FALSE(bad.ok());
  ASSERT_EQ(bad.errors().size(), 2u) << bad.message();
  EXPECT_THAT(bad.errors()[0].message, HasSubstr("image id -2 is negative"));
  EXPECT_THAT(bad.errors()[1].message, HasSubstr("image id 1 is listed twice"));
  const auto no_folder = readBopScene(dir + "/nothing", {0});
  ASSERT_FALSE(no_folder.ok());
  EXPECT_THAT(no_folder.errors()[0].message, HasSubstr("not a BOP scene folder"));
}

TEST(Bop, MissingFilesAreNamed) {
  const std::string dir = makeScene();
  fs::remove(dir + "/depth/000001.tif");
  const auto no_depth = readBopScene(dir, {0, 1});
  ASSERT_FALSE(no_depth.ok());
  ASSERT_EQ(no_depth.errors().size(), 1u) << no_depth.message();
  EXPECT_EQ(no_depth.errors()[0].file, dir + "/depth/000001.png");
  EXPECT_THAT(no_depth.errors()[0].message, HasSubstr("depth image of BOP image 1: missing file"));

  fs::remove(dir + "/scene_gt.json");
  const auto no_gt = readBopScene(dir, {0});
  ASSERT_FALSE(no_gt.ok());
  EXPECT_EQ(no_gt.errors()[0].file, dir + "/scene_gt.json");
  EXPECT_THAT(no_gt.errors()[0].message, HasSubstr("cannot open file"));
}

TEST(Bop, LoadViewNamesAMissingMaskAndRefusesOtherFrames) {
  const std::string dir = makeScene();
  const auto s = readBopScene(dir, {0, 1});
  ASSERT_TRUE(s.ok()) << s.message();
  fs::remove(dir + "/mask_visib/000001_000001.png");
  const auto v = loadView(*s, 1, kBopFrame);
  ASSERT_FALSE(v.ok());
  ASSERT_EQ(v.errors().size(), 1u) << v.message();
  EXPECT_EQ(v.errors()[0].file, dir + "/mask_visib/000001_000001.png");
  EXPECT_THAT(v.errors()[0].message, HasSubstr("missing visible-mask of instance 1"));

  const auto frame = loadView(*s, 0, "000000");
  ASSERT_FALSE(frame.ok());
  EXPECT_THAT(frame.errors()[0].message, HasSubstr("single frame 'bop'"));
}

TEST(Bop, MaskOfAnotherSizeIsNamed) {
  const std::string dir = makeScene();
  writeGreyPng(dir + "/mask_visib/000000_000000.png", 32, 24, 8, std::vector<std::uint16_t>(32 * 24, 255));
  writeGreyPng(dir + "/mask_visib/000000_000001.png", 32, 24, 8, std::vector<std::uint16_t>(32 * 24, 0));
  const auto s = readBopScene(dir, {0});
  ASSERT_TRUE(s.ok()) << s.message();
  const auto v = loadView(*s, 0, kBopFrame);
  ASSERT_FALSE(v.ok());
  ASSERT_EQ(v.errors().size(), 1u) << v.message();
  EXPECT_EQ(v.errors()[0].file, dir + "/mask_visib/000000_000000.png");
  EXPECT_THAT(v.errors()[0].message, HasSubstr("mask is 32x24 but the depth image"));
}

// ---- malformed JSON: one edit of the committed files, the first error pinned

struct Edit {
  const char* file;  // "scene_camera.json" or "scene_gt.json"
  const char* from;
  const char* to;
};

struct Case {
  const char* name;
  std::vector<Edit> edits;
  std::vector<int> image_ids;
  const char* file;
  int line;
  const char* key;
  const char* reason;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class MalformedBop : public ::testing::TestWithParam<Case> {};

TEST_P(MalformedBop, ReportsFileLineKeyAndReason) {
  const Case& c = GetParam();
  const std::string dir = makeScene();
  for (const Edit& e : c.edits) {
    const std::string path = dir + "/" + e.file;
    writeText(path, edited(readText(path), e.from, e.to));
  }
  const auto s = readBopScene(dir, c.image_ids);
  ASSERT_FALSE(s.ok()) << c.name << " was accepted";
  const Diagnostic& d = s.errors().front();
  EXPECT_EQ(d.file, dir + "/" + c.file) << d.str();
  EXPECT_EQ(d.line, c.line) << d.str();
  EXPECT_EQ(d.key, c.key) << d.str();
  EXPECT_THAT(d.message, HasSubstr(c.reason)) << d.str();
}

const char* const kCam = "scene_camera.json";
const char* const kGt = "scene_gt.json";
const char* const kPose0 =
    R"(, "cam_R_w2c": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0], "cam_t_w2c": [0.0, 0.0, 0.0])";
const char* const kPose1 =
    R"(, "cam_R_w2c": [0.8660254, -0.5, 0.0, 0.5, 0.8660254, 0.0, 0.0, 0.0, 1.0], "cam_t_w2c": [100.0, -200.0, 1500.0])";

const Case kCases[] = {
    {"cam_K_short", {{kCam, "[60.0, 0.0, 32.0, 0.0, 61.0, 24.0, 0.0, 0.0, 1.0]", "[60.0, 0.0, 32.0]"}}, {0, 1},
     kCam, 3, "1.cam_K", "expected 9 numbers, got 3"},
    {"cam_K_last_row", {{kCam, "61.0, 24.0, 0.0, 0.0, 1.0]", "61.0, 24.0, 0.0, 0.0, 2.0]"}}, {0, 1},
     kCam, 3, "1.cam_K", "must be [fx, s, cx, 0, fy, cy, 0, 0, 1]"},
    {"depth_scale_zero", {{kCam, R"("depth_scale": 0.1)", R"("depth_scale": 0)"}}, {0, 1},
     kCam, 3, "1.depth_scale", "must be > 0"},
    {"rotation_not_orthonormal", {{kCam, "[0.8660254, -0.5,", "[0.8660254, 0.5,"}}, {0, 1},
     kCam, 3, "1.cam_R_w2c", "is not a rotation matrix"},
    {"translation_missing", {{kCam, R"(, "cam_t_w2c": [100.0, -200.0, 1500.0])", ""}}, {0, 1},
     kCam, 3, "1.cam_t_w2c", "cam_R_w2c and cam_t_w2c come together"},
    {"translation_short", {{kCam, "[100.0, -200.0, 1500.0]", "[100.0, -200.0]"}}, {0, 1},
     kCam, 3, "1.cam_t_w2c", "expected 3 numbers, got 2"},
    {"pose_only_on_some", {{kCam, kPose0, ""}}, {0, 1},
     kCam, 2, "0.cam_R_w2c", "other listed images have world poses"},
    {"no_poses_two_images", {{kCam, kPose0, ""}, {kCam, kPose1, ""}}, {0, 1},
     kCam, 3, "1.cam_R_w2c", "only one image can be used"},
    {"image_not_listed", {}, {0, 7}, kCam, 1, "7", "no entry for image id 7"},
    {"obj_id_zero", {{kGt, R"("cam_t_m2c": [50.0, 0.0, 900.0], "obj_id": 12)", R"("cam_t_m2c": [50.0, 0.0, 900.0], "obj_id": 0)"}},
     {0, 1}, kGt, 2, "0[1].obj_id", "must be between 1"},
    {"obj_id_missing", {{kGt, R"("obj_id": 5}])", R"("object": 5}])"}}, {0, 1},
     kGt, 3, "1[1].obj_id", "missing required key"},
    {"gt_not_a_list", {{kGt, R"("1": [{)", R"("1": {"x": [{)"}, {kGt, "}]\n}", "}]}\n}"}}, {0, 1},
     kGt, 3, "1", "expected a list"},
    {"json_syntax", {{kGt, "\n}", "\n"}}, {0, 1}, kGt, 5, "", "syntax error"},
};

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedBop, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return tangent::testing::caseName(param_info.param.name);
                         });

}  // namespace
}  // namespace tangent::perception
