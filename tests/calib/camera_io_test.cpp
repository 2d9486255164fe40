#include "tangent/calib/camera_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "calib_fixture.hpp"

namespace tangent::calib {
namespace {

using ::testing::HasSubstr;

CameraModel sample() {
  CameraModel c;
  c.name = "wrist";
  c.width = 640;
  c.height = 480;
  c.K << 604.5, 0, 319.25, 0, 604.125, 241.7, 0, 0, 1;
  c.distortion_model = DistortionModel::kPlumbBob;
  c.distortion = {0.081, -0.187, 0.0007, -0.0004, 0.09};
  return c;
}

CameraModel ok(const Result<CameraModel>& r) {
  if (!r) ADD_FAILURE() << r.message();
  return r ? *r : CameraModel{};
}

// the first problem found (readers report in document order)
Diagnostic bad(const Result<CameraModel>& r) {
  if (r) ADD_FAILURE() << "accepted";
  return r ? Diagnostic{"", 0, 0, "", "(accepted)"} : r.error();
}

TEST(CameraIo, EveryFormatRoundTrips) {
  for (auto format : {IntrinsicsFormat::kTangent, IntrinsicsFormat::kOpenCv,
                      IntrinsicsFormat::kRosCameraInfo}) {
    const CameraModel c = sample();
    const std::string text = writeIntrinsics(c, format);
    const CameraModel back = ok(parseIntrinsics(text, "cam.yaml"));
    EXPECT_EQ(back.width, 640);
    EXPECT_EQ(back.height, 480);
    EXPECT_EQ(back.K, c.K) << text;
    EXPECT_EQ(back.distortion_model, DistortionModel::kPlumbBob);
    EXPECT_EQ(back.distortion, c.distortion);
  }
}

using testing::fisheyeCamera;

TEST(CameraIo, FisheyeRoundTripsInEveryFormat) {
  for (auto format : {IntrinsicsFormat::kTangent, IntrinsicsFormat::kOpenCv, IntrinsicsFormat::kRosCameraInfo}) {
    const CameraModel c = fisheyeCamera();
    const std::string text = writeIntrinsics(c, format);
    const CameraModel back = ok(parseIntrinsics(text, "cam.yaml"));
    EXPECT_EQ(back.K, c.K) << text;
    EXPECT_EQ(back.distortion_model, DistortionModel::kFisheye) << text;
    EXPECT_EQ(back.distortion, c.distortion) << text;
  }
  // each format names the model the way its own tools do
  EXPECT_THAT(writeIntrinsics(fisheyeCamera(), IntrinsicsFormat::kTangent),
              HasSubstr("distortion: {model: fisheye, coeffs: [-0.0081, 0.0452, -0.0418, 0.0079]}"));
  EXPECT_THAT(writeIntrinsics(fisheyeCamera(), IntrinsicsFormat::kOpenCv), HasSubstr("rows: 4\n   cols: 1"));
  EXPECT_THAT(writeIntrinsics(fisheyeCamera(), IntrinsicsFormat::kOpenCv), HasSubstr("fisheye_model: 1"));
  EXPECT_THAT(writeIntrinsics(fisheyeCamera(), IntrinsicsFormat::kRosCameraInfo), HasSubstr("distortion_model: equidistant"));
}

TEST(CameraIo, OpenCvFourCoefficientsArePlumbBobUnlessMarkedFisheye) {
  const std::string head =
      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n   rows: 3\n"
      "   cols: 3\n   dt: d\n   data: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n"
      "distortion_coefficients: !!opencv-matrix\n   rows: 4\n   cols: 1\n   dt: d\n   data: [0.1, 0.01, 0.001, 0.0001]\n";
  const CameraModel plumb = ok(parseIntrinsics(head, "cv.yaml"));
  EXPECT_EQ(plumb.distortion_model, DistortionModel::kPlumbBob);
  EXPECT_EQ(plumb.distortion[4], 0.0);
  const CameraModel fish = ok(parseIntrinsics(head + "fisheye_model: 1\n", "cv.yaml"));
  EXPECT_EQ(fish.distortion_model, DistortionModel::kFisheye);
  EXPECT_EQ(fish.distortion[3], 0.0001);
  // the tangent format reads ROS's and Kalibr's name for the model too
  const CameraModel named = ok(parseIntrinsics(
      "format: tangent/camera\nversion: 1\nwidth: 640\nheight: 480\nK: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n"
      "distortion: {model: equidistant, coeffs: [0.1, 0, 0, 0]}\n",
      "ours.yaml"));
  EXPECT_EQ(named.distortion_model, DistortionModel::kFisheye);
}

TEST(CameraIo, TangentFormatKeepsThePose) {
  CameraModel c = sample();
  c.T_base_camera.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  c.T_base_camera.translation() = Eigen::Vector3d(0.1, -0.2, 1.3);
  const CameraModel back = ok(parseIntrinsics(writeIntrinsics(c, IntrinsicsFormat::kTangent), "c.yaml"));
  EXPECT_TRUE(back.T_base_camera.isApprox(c.T_base_camera, 1e-15));
  EXPECT_EQ(back.name, "wrist");
}

TEST(CameraIo, ReadsTheBundledSamples) {
  const std::string dir = std::string(TANGENT_SOURCE_DIR) + "/data/samples/";
  const CameraModel cv = ok(readIntrinsics(dir + "scene/cam_right_opencv.yaml"));
  EXPECT_DOUBLE_EQ(cv.fx(), 912.5);
  EXPECT_DOUBLE_EQ(cv.distortion[1], -0.025);
  const CameraModel ros = ok(readIntrinsics(dir + "scene/cam_top_ros.yaml"));
  EXPECT_EQ(ros.name, "top");
  EXPECT_DOUBLE_EQ(ros.cy(), 358.8);
  const CameraModel ours = ok(readIntrinsics(dir + "camera.yaml"));
  EXPECT_EQ(ours.width, 640);
}

TEST(CameraIo, MalformedFilesNameLineAndKey) {
  {
    const Diagnostic e = bad(parseIntrinsics(
        "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0]\n",
        "ros.yaml"));
    EXPECT_EQ(e.line, 6);
    EXPECT_EQ(e.key, "camera_matrix.data");
  }
  {
    const Diagnostic e = bad(parseIntrinsics(
        "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n"
        "distortion_model: omni\n",
        "ros.yaml"));
    EXPECT_EQ(e.line, 7);
    EXPECT_THAT(e.message, HasSubstr("unsupported distortion model 'omni'"));
  }
  {  // an equidistant (fisheye) camera_info with plumb-bob's five coefficients
    const Diagnostic e = bad(parseIntrinsics(
        "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n"
        "distortion_model: equidistant\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0.1, 0, 0, 0, 0]\n",
        "ros.yaml"));
    EXPECT_EQ(e.line, 9);  // where the coefficient map starts
    EXPECT_EQ(e.key, "distortion_coefficients");
    EXPECT_THAT(e.message, HasSubstr("4 coefficients k1, k2, k3, k4, got 5"));
  }
  {
    const Diagnostic e = bad(parseIntrinsics(
        "format: tangent/camera\nversion: 1\nwidth: 640\nheight: 480\nK: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n"
        "distortion:\n  model: fisheye\n  coeffs: [0.1, 0.2, 0.3]\n",
        "ours.yaml"));
    EXPECT_EQ(e.line, 8);
    EXPECT_EQ(e.key, "distortion.coeffs");
  }
  {
    const Diagnostic e = bad(parseIntrinsics(
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n   rows: 3\n"
        "   cols: 3\n   dt: d\n   data: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n"
        "distortion_coefficients: !!opencv-matrix\n   rows: 8\n   cols: 1\n   dt: d\n"
        "   data: [0.1, 0, 0, 0, 0, 0.5, 0, 0]\n",
        "cv.yaml"));
    EXPECT_EQ(e.line, 10);
    EXPECT_THAT(e.message, HasSubstr("only plumb_bob"));
  }
  {
    const Diagnostic e = bad(parseIntrinsics(
        "format: tangent/camera\nversion: 1\nwidth: 640\nheight: 480\nK: [600, 0, 320, 0, .nan, 240, 0, 0, 1]\n",
        "ours.yaml"));
    EXPECT_EQ(e.line, 5);
    EXPECT_EQ(e.key, "K[4]");
  }
  {
    const Diagnostic e = bad(parseIntrinsics("image_height: 480\n", "none.yaml"));
    EXPECT_EQ(e.key, "camera_matrix");
  }
  {
    const Diagnostic e = bad(readIntrinsics("/no/such/camera.yaml"));
    EXPECT_THAT(e.str(), HasSubstr("/no/such/camera.yaml:0:0: cannot open file"));
  }
}

// the tangent/camera header is checked by the core reader, as for every other tangent/ format
TEST(CameraIo, TheHeaderIsTheCoresCheck) {
  const std::string body = "width: 640\nheight: 480\nK: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n";
  EXPECT_EQ(bad(parseIntrinsics("format: tangent/camera\nversion: 2\n" + body, "c.yaml")).str(),
            "c.yaml:2:10: version: unsupported version 2 (this build reads tangent/camera version 1)");
  EXPECT_EQ(bad(parseIntrinsics("format: tangent/board\nversion: 1\n" + body, "c.yaml")).str(),
            "c.yaml:1:9: format: unknown format 'tangent/board' (expected 'tangent/camera')");
  EXPECT_EQ(bad(parseIntrinsics("format: tangent/camera\n" + body, "c.yaml")).str(),
            "c.yaml:1:1: version: missing required key");
}

TEST(CameraIo, EveryProblemIsReportedInOnePass) {
  const auto ours = parseIntrinsics(
      "format: tangent/camera\nversion: 1\nwidth: 0\nheight: 480\nK: [600, 0, 320, 0, 600, 240, 0, 0]\n"
      "distortion: {model: plumb_bob, coeffs: [0.1, 0.2, 0.3]}\n",
      "ours.yaml");
  ASSERT_FALSE(ours);
  ASSERT_EQ(ours.errors().size(), 3u) << ours.message();
  EXPECT_EQ(ours.errors()[0].str(), "ours.yaml:3:8: width: expected a positive integer (at most 1000000), got 0");
  EXPECT_EQ(ours.errors()[1].str(), "ours.yaml:5:4: K: expected 9 numbers, got 8");
  EXPECT_EQ(ours.errors()[2].str(), "ours.yaml:6:40: distortion.coeffs: expected 4, 5, 8, 12 or 14 coefficients, got 3");
  const auto ros = parseIntrinsics(
      "image_width: 640\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [600, 0, 320, 0, 600, 240, 0, 0, x]\n",
      "ros.yaml");
  ASSERT_FALSE(ros);
  ASSERT_EQ(ros.errors().size(), 2u) << ros.message();
  EXPECT_EQ(ros.errors()[0].str(), "ros.yaml:1:1: image_height: missing required key");
  EXPECT_EQ(ros.errors()[1].str(), "ros.yaml:5:42: camera_matrix.data[8]: expected a number, got 'x'");
}

}  // namespace
}  // namespace tangent::calib
