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

CameraModel ok(const CameraResult& r) {
  if (const auto* e = std::get_if<FileError>(&r)) ADD_FAILURE() << e->str();
  static CameraModel empty;
  const auto* c = std::get_if<CameraModel>(&r);
  return c ? *c : empty;
}

FileError bad(const CameraResult& r) {
  static FileError none{"", 0, 0, "", "(accepted)"};
  if (std::holds_alternative<CameraModel>(r)) ADD_FAILURE() << "accepted";
  const auto* e = std::get_if<FileError>(&r);
  return e ? *e : none;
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
    const FileError e = bad(parseIntrinsics(
        "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0]\n",
        "ros.yaml"));
    EXPECT_EQ(e.line, 6);
    EXPECT_EQ(e.key, "camera_matrix.data");
  }
  {
    const FileError e = bad(parseIntrinsics(
        "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n"
        "distortion_model: omni\n",
        "ros.yaml"));
    EXPECT_EQ(e.line, 7);
    EXPECT_THAT(e.message, HasSubstr("unsupported distortion model 'omni'"));
  }
  {  // an equidistant (fisheye) camera_info with plumb-bob's five coefficients
    const FileError e = bad(parseIntrinsics(
        "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n"
        "distortion_model: equidistant\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0.1, 0, 0, 0, 0]\n",
        "ros.yaml"));
    EXPECT_EQ(e.line, 9);  // where the coefficient map starts
    EXPECT_EQ(e.key, "distortion_coefficients");
    EXPECT_THAT(e.message, HasSubstr("4 coefficients k1, k2, k3, k4, got 5"));
  }
  {
    const FileError e = bad(parseIntrinsics(
        "format: tangent/camera\nversion: 1\nwidth: 640\nheight: 480\nK: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n"
        "distortion:\n  model: fisheye\n  coeffs: [0.1, 0.2, 0.3]\n",
        "ours.yaml"));
    EXPECT_EQ(e.line, 8);
    EXPECT_EQ(e.key, "distortion.coeffs");
  }
  {
    const FileError e = bad(parseIntrinsics(
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n   rows: 3\n"
        "   cols: 3\n   dt: d\n   data: [600, 0, 320, 0, 600, 240, 0, 0, 1]\n"
        "distortion_coefficients: !!opencv-matrix\n   rows: 8\n   cols: 1\n   dt: d\n"
        "   data: [0.1, 0, 0, 0, 0, 0.5, 0, 0]\n",
        "cv.yaml"));
    EXPECT_EQ(e.line, 10);
    EXPECT_THAT(e.message, HasSubstr("only plumb_bob"));
  }
  {
    const FileError e = bad(parseIntrinsics(
        "format: tangent/camera\nversion: 1\nwidth: 640\nheight: 480\nK: [600, 0, 320, 0, .nan, 240, 0, 0, 1]\n",
        "ours.yaml"));
    EXPECT_EQ(e.line, 5);
    EXPECT_EQ(e.key, "K[4]");
  }
  {
    const FileError e = bad(parseIntrinsics("image_height: 480\n", "none.yaml"));
    EXPECT_EQ(e.key, "camera_matrix");
  }
  {
    const FileError e = bad(readIntrinsics("/no/such/camera.yaml"));
    EXPECT_THAT(e.str(), HasSubstr("/no/such/camera.yaml:0:0: cannot open file"));
  }
}

}  // namespace
}  // namespace tangent::calib
