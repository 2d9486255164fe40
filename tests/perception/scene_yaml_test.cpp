// The scene.yaml pieces that render specs share (perception/src/detail/scene_yaml.*): object keys
// and the camera distortion map, read and written.
#include "detail/scene_yaml.hpp"

#include <gtest/gtest.h>

#include <string>

namespace tangent::perception {
namespace {

using tangent::detail::YamlReader;

struct Parsed {
  Diagnostics errors;
  YamlReader r{"t.yaml", &errors};
  std::optional<tangent::detail::YamlNode> root;
  explicit Parsed(const std::string& text) { root = r.parse(text); }
};

TEST(SceneYaml, ObjectKeysWithDefaults) {
  Parsed p("id: 7\n");
  ASSERT_TRUE(p.root);
  SceneObject o;
  readSceneObjectKeys(p.r, *p.root, &o);
  EXPECT_TRUE(p.errors.empty());
  EXPECT_EQ(o.id, 7);
  EXPECT_EQ(o.name, "obj_7");
  EXPECT_EQ(o.role, ObjectRole::kObstacle);
  EXPECT_EQ(o.margin_m, 0.0);
}

TEST(SceneYaml, ObjectKeysAllGiven) {
  Parsed p("id: 3\nname: mug\nrole: target\nmargin: 0.01\n");
  SceneObject o;
  readSceneObjectKeys(p.r, *p.root, &o);
  EXPECT_TRUE(p.errors.empty()) << joinDiagnostics(p.errors);
  EXPECT_EQ(o.name, "mug");
  EXPECT_EQ(o.role, ObjectRole::kTarget);
  EXPECT_EQ(o.margin_m, 0.01);
}

TEST(SceneYaml, ObjectKeyErrorsNameLineAndKey) {
  Parsed p("id: 0\nrole: shelf\nmargin: -1\n");
  SceneObject o;
  readSceneObjectKeys(p.r, *p.root, &o);
  ASSERT_EQ(p.errors.size(), 3u) << joinDiagnostics(p.errors);
  EXPECT_EQ(p.errors[0].key, "id");
  EXPECT_EQ(p.errors[0].line, 1);
  EXPECT_NE(p.errors[0].message.find("between 1 and 65535"), std::string::npos);
  EXPECT_EQ(p.errors[1].key, "role");
  EXPECT_EQ(p.errors[1].line, 2);
  EXPECT_NE(p.errors[1].message.find("unknown role 'shelf'"), std::string::npos);
  EXPECT_EQ(p.errors[2].key, "margin");
  EXPECT_EQ(p.errors[2].line, 3);
}

calib::CameraModel readDistortion(const std::string& text, Diagnostics* errors, bool* ok) {
  YamlReader r("t.yaml", errors);
  auto root = r.parse("distortion: " + text + "\n");
  calib::CameraModel cam;
  *ok = root && readCameraDistortion(r, r.required(*root, "distortion"), &cam);
  return cam;
}

TEST(SceneYaml, DistortionModels) {
  Diagnostics errors;
  bool ok = false;
  auto cam = readDistortion("{model: plumb_bob, coeffs: [0.1, -0.2, 0.001, 0.002, 0.05]}", &errors, &ok);
  ASSERT_TRUE(ok) << joinDiagnostics(errors);
  EXPECT_EQ(cam.distortion_model, calib::DistortionModel::kPlumbBob);
  EXPECT_EQ(cam.distortion[4], 0.05);
  cam = readDistortion("{model: plumb_bob, coeffs: [0.1, -0.2, 0.001, 0.002]}", &errors, &ok);
  ASSERT_TRUE(ok);
  EXPECT_EQ(cam.distortion[4], 0.0);  // k3 left out
  cam = readDistortion("{model: equidistant, coeffs: [0.1, 0.01, 0.001, 0.0001]}", &errors, &ok);
  ASSERT_TRUE(ok);
  EXPECT_EQ(cam.distortion_model, calib::DistortionModel::kFisheye);
  cam = readDistortion("{model: none}", &errors, &ok);
  ASSERT_TRUE(ok);
  EXPECT_EQ(cam.distortion_model, calib::DistortionModel::kNone);
  EXPECT_TRUE(errors.empty());
}

TEST(SceneYaml, DistortionErrors) {
  Diagnostics errors;
  bool ok = true;
  readDistortion("{model: fisheye, coeffs: [0.1, 0.2, 0.3, 0.4, 0.5]}", &errors, &ok);
  EXPECT_FALSE(ok);
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors.back().key, "distortion.coeffs");
  errors.clear();
  readDistortion("{model: rational}", &errors, &ok);
  EXPECT_FALSE(ok);
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors.back().key, "distortion.model");
  EXPECT_NE(errors.back().message.find("unknown distortion model 'rational'"), std::string::npos);
}

TEST(SceneYaml, DistortionWrittenReadsBackExactly) {
  calib::CameraModel cam;
  EXPECT_EQ(cameraDistortionYaml(cam), "");  // no distortion: nothing written
  for (auto model : {calib::DistortionModel::kPlumbBob, calib::DistortionModel::kFisheye}) {
    cam.distortion_model = model;
    cam.distortion = {0.1 / 3, -0.2, 1e-17, 0.002, model == calib::DistortionModel::kFisheye ? 0.0 : 0.7};
    Diagnostics errors;
    bool ok = false;
    const auto back = readDistortion(cameraDistortionYaml(cam), &errors, &ok);
    ASSERT_TRUE(ok) << cameraDistortionYaml(cam) << ": " << joinDiagnostics(errors);
    EXPECT_EQ(back.distortion_model, model);
    EXPECT_EQ(back.distortion, cam.distortion);
  }
}

}  // namespace
}  // namespace tangent::perception
