#include "tangent/calib/intrinsics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <algorithm>
#include <random>

#include "calib_fixture.hpp"
#include "tangent/calib/synthetic.hpp"

namespace tangent::calib {
namespace {

using ::testing::HasSubstr;
using testing::charuco;
using testing::chessboard;
using testing::fisheyeCamera;
using testing::trueCamera;

struct Rendered {
  std::vector<BoardDetection> detections;
  double true_error_rms_px = 0;  // detected corners vs the true projections
};

// renders `count` noisy, blurred, unevenly lit views and detects the board in each
Rendered renderAndDetect(const BoardSpec& board, int count, unsigned seed, const CameraModel& cam = trueCamera(),
                         double min_distance_m = 0.35, double max_distance_m = 0.75, int may_miss = 0) {
  std::mt19937 rng(seed);
  const auto poses = sampleBoardViews(board, cam, count, min_distance_m, max_distance_m, 45 * M_PI / 180, 5, rng);
  EXPECT_EQ(static_cast<int>(poses.size()), count);
  const BoardTexture tex(board);
  Rendered out;
  double sum = 0;
  int n = 0;
  std::uniform_real_distribution<double> uni(0, 1);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    SyntheticOptions o;
    o.noise_sigma = 2.0;
    o.blur_sigma_px = 0.5 + 0.4 * uni(rng);
    o.light_gradient = 0.5 * uni(rng);
    o.light_angle_rad = 2 * M_PI * uni(rng);
    o.seed = seed * 100 + static_cast<unsigned>(i);
    const Image8 img = renderBoardView(tex, cam, poses[i], o);
    auto d = detectBoard(board, img, DetectOptions{}, "view" + std::to_string(i));
    if (may_miss == 0) {
      EXPECT_TRUE(d.ok) << d.image << ": " << d.reason << " at " << poses[i].translation().transpose();
    }
    if (!d.ok) {
      --may_miss;
      EXPECT_GE(may_miss, 0) << "too many views without a detection; last: " << d.image << ": " << d.reason;
    }
    const auto truth = projectCorners(board, cam, poses[i]);
    for (std::size_t k = 0; k < d.ids.size(); ++k) {
      const double e2 = (d.corners_px[k] - *truth[static_cast<std::size_t>(d.ids[k])]).squaredNorm();
      sum += e2;
      ++n;
    }
    out.detections.push_back(std::move(d));
  }
  out.true_error_rms_px = n ? std::sqrt(sum / n) : 0;
  return out;
}

// every corner of the board at its true projection, plus Gaussian noise of sigma px per axis
BoardDetection projectedDetection(const BoardSpec& board, const CameraModel& cam, const Eigen::Isometry3d& T_camera_board,
                                  double sigma_px = 0, std::mt19937* rng = nullptr) {
  BoardDetection d;
  d.ok = true;
  d.width = cam.width;
  d.height = cam.height;
  std::normal_distribution<double> noise(0.0, sigma_px > 0 ? sigma_px : 1.0);
  const auto truth = projectCorners(board, cam, T_camera_board);
  for (int id = 0; id < board.cornerCount(); ++id) {
    d.ids.push_back(id);
    Eigen::Vector2d px = *truth[static_cast<std::size_t>(id)];
    if (sigma_px > 0) px += Eigen::Vector2d(noise(*rng), noise(*rng));
    d.corners_px.push_back(px);
  }
  return d;
}

void expectWithinHalfPercent(const CameraModel& got, const CameraModel& truth = trueCamera()) {
  EXPECT_LT(std::abs(got.fx() / truth.fx() - 1), 0.005) << got.fx();
  EXPECT_LT(std::abs(got.fy() / truth.fy() - 1), 0.005) << got.fy();
  EXPECT_LT(std::abs(got.cx() / truth.cx() - 1), 0.005) << got.cx();
  EXPECT_LT(std::abs(got.cy() / truth.cy() - 1), 0.005) << got.cy();
}

TEST(Intrinsics, CharucoRecoversKWithinHalfPercentFromNoisyImages) {
  const BoardSpec board = charuco();
  const Rendered r = renderAndDetect(board, 18, 11);
  auto result = calibrateIntrinsics(board, r.detections, IntrinsicsOptions{}, "views");
  ASSERT_TRUE(result) << result.message();
  const auto& cal = *result;
  const CameraModel truth = trueCamera();
  std::printf("charuco: fx %.3f (%.4f%%) fy %.3f (%.4f%%) cx %.3f (%.4f%%) cy %.3f (%.4f%%) rms %.4f px, "
              "true corner error %.4f px\n",
              cal.camera.fx(), 100 * (cal.camera.fx() / truth.fx() - 1), cal.camera.fy(),
              100 * (cal.camera.fy() / truth.fy() - 1), cal.camera.cx(), 100 * (cal.camera.cx() / truth.cx() - 1),
              cal.camera.cy(), 100 * (cal.camera.cy() / truth.cy() - 1), cal.rms_px, r.true_error_rms_px);
  expectWithinHalfPercent(cal.camera);
  EXPECT_EQ(cal.views.size(), 18u);
  // the residual left after the fit is the detection error minus what the fit absorbs
  EXPECT_GT(cal.rms_px, 0.6 * r.true_error_rms_px);
  EXPECT_LT(cal.rms_px, 1.1 * r.true_error_rms_px);
}

TEST(Intrinsics, ChessboardRecoversKWithinHalfPercentFromNoisyImages) {
  const BoardSpec board = chessboard();
  const Rendered r = renderAndDetect(board, 16, 12);
  auto result = calibrateIntrinsics(board, r.detections, IntrinsicsOptions{}, "views");
  ASSERT_TRUE(result) << result.message();
  const auto& cal = *result;
  std::printf("chessboard: fx %.3f fy %.3f cx %.3f cy %.3f rms %.4f px, true corner error %.4f px\n", cal.camera.fx(),
              cal.camera.fy(), cal.camera.cx(), cal.camera.cy(), cal.rms_px, r.true_error_rms_px);
  expectWithinHalfPercent(cal.camera);
  EXPECT_GT(cal.rms_px, 0.6 * r.true_error_rms_px);
  EXPECT_LT(cal.rms_px, 1.1 * r.true_error_rms_px);
}

// With exact corners plus Gaussian noise of sigma px per coordinate, the reported RMS (OpenCV's
// 2D definition) must come out near sigma * sqrt(2), less the share the fit absorbs.
TEST(Intrinsics, ReportedRmsMatchesInjectedCornerNoise) {
  const BoardSpec board = charuco();
  const CameraModel cam = trueCamera();
  std::mt19937 rng(41);
  const auto poses = sampleBoardViews(board, cam, 20, 0.35, 0.75, 45 * M_PI / 180, 5, rng);
  for (double sigma : {0.1, 0.5}) {
    std::vector<BoardDetection> views;
    int points = 0;
    for (const auto& T : poses) {
      const BoardDetection d = projectedDetection(board, cam, T, sigma, &rng);
      points += board.cornerCount();
      views.push_back(d);
    }
    auto result = calibrateIntrinsics(board, views, IntrinsicsOptions{}, "views");
    ASSERT_TRUE(result) << result.message();
    const auto& cal = *result;
    // 2 residuals per point, 9 intrinsics + 6 per view fitted
    const double expected = sigma * std::sqrt(2.0) * std::sqrt(1.0 - (9.0 + 6.0 * 20) / (2.0 * points));
    std::printf("injected %.2f px per axis: reported RMS %.4f px, expected %.4f px\n", sigma, cal.rms_px, expected);
    EXPECT_NEAR(cal.rms_px, expected, 0.05 * expected);
    if (sigma < 0.2) expectWithinHalfPercent(cal.camera);
    double per_view = 0;
    for (const auto& v : cal.views) per_view += v.rms_px * v.rms_px * v.corners;
    EXPECT_NEAR(std::sqrt(per_view / points), cal.rms_px, 1e-6);
  }
}

// Largest pixel distance between the two cameras' projections of the same rays, over the
// part of the field the board views covered (what matters for lifting and PnP, where the
// coefficients alone are not comparable one by one).
double worstProjectionDifferencePx(const CameraModel& a, const CameraModel& b, double max_angle_rad) {
  double worst = 0;
  for (double theta = 0; theta <= max_angle_rad; theta += max_angle_rad / 20)
    for (double phi = 0; phi < 2 * M_PI; phi += M_PI / 12) {
      const Eigen::Vector3d ray(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      worst = std::max(worst, (*a.project(ray) - *b.project(ray)).norm());
    }
  return worst;
}

// Renders `count` fisheye views of `board`, calibrates with the fisheye model and checks K, the
// projection over the field and the reported RMS. Where a fisheye squeezes the board near the
// edge of its field a few views go undetected, as in a real session; the fit stands on the rest.
void expectFisheyeRecovered(const BoardSpec& board, int count, unsigned seed, const char* what) {
  const Rendered r = renderAndDetect(board, count, seed, fisheyeCamera(), 0.18, 0.32, 3);
  IntrinsicsOptions options;
  options.model = DistortionModel::kFisheye;
  auto result = calibrateIntrinsics(board, r.detections, options, "views");
  ASSERT_TRUE(result) << result.message();
  const IntrinsicsResult& cal = *result;
  const CameraModel truth = fisheyeCamera();
  std::printf("%s: fx %.3f (%.4f%%) fy %.3f (%.4f%%) cx %.3f (%.4f%%) cy %.3f (%.4f%%) k %.4f %.4f %.4f %.4f, rms %.4f px, "
              "true corner error %.4f px, worst projection difference to 50 deg %.3f px\n",
              what, cal.camera.fx(), 100 * (cal.camera.fx() / truth.fx() - 1), cal.camera.fy(),
              100 * (cal.camera.fy() / truth.fy() - 1), cal.camera.cx(), 100 * (cal.camera.cx() / truth.cx() - 1),
              cal.camera.cy(), 100 * (cal.camera.cy() / truth.cy() - 1), cal.camera.distortion[0], cal.camera.distortion[1],
              cal.camera.distortion[2], cal.camera.distortion[3], cal.rms_px, r.true_error_rms_px,
              worstProjectionDifferencePx(cal.camera, truth, 50 * M_PI / 180));
  EXPECT_EQ(cal.camera.distortion_model, DistortionModel::kFisheye);
  EXPECT_EQ(cal.camera.distortion[4], 0.0);
  expectWithinHalfPercent(cal.camera, truth);
  EXPECT_LT(worstProjectionDifferencePx(cal.camera, truth, 50 * M_PI / 180), 0.5);
  EXPECT_GT(cal.rms_px, 0.6 * r.true_error_rms_px);
  EXPECT_LT(cal.rms_px, 1.1 * r.true_error_rms_px);
}

TEST(Intrinsics, FisheyeCharucoRecoversKWithinHalfPercentFromNoisyImages) {
  expectFisheyeRecovered(charuco(), 18, 21, "fisheye charuco");
}

TEST(Intrinsics, FisheyeChessboardRecoversKWithinHalfPercentFromNoisyImages) {
  expectFisheyeRecovered(chessboard(), 12, 22, "fisheye chessboard");
}

TEST(Intrinsics, FisheyeOptionsThatDoNotApplyAreRefused) {
  std::vector<BoardDetection> views;  // the option check comes after the view count, so give views
  const BoardSpec board = charuco();
  const CameraModel cam = fisheyeCamera();
  std::mt19937 rng(3);
  for (const auto& T : sampleBoardViews(board, cam, 6, 0.2, 0.4, 0.6, 5, rng)) views.push_back(projectedDetection(board, cam, T));
  IntrinsicsOptions o;
  o.model = DistortionModel::kFisheye;
  o.fix_tangential = true;
  auto r = calibrateIntrinsics(board, views, o, "views");
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error().message, HasSubstr("tangential"));
  o.fix_tangential = false;
  o.model = DistortionModel::kNone;
  r = calibrateIntrinsics(board, views, o, "views");
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error().message, HasSubstr("distortion model"));
  // exact corners: the fisheye fit reproduces the camera to rounding, with k3 and k4 held at 0
  o.model = DistortionModel::kFisheye;
  o.fix_k3 = true;
  r = calibrateIntrinsics(board, views, o, "views");
  ASSERT_TRUE(r) << r.message();
  EXPECT_EQ(r->camera.distortion[2], 0.0);
  EXPECT_EQ(r->camera.distortion[3], 0.0);
}

TEST(Intrinsics, TooFewViewsSaysHowManyAreNeededAndFound) {
  std::vector<BoardDetection> views(6);
  views[0].ok = views[1].ok = true;
  auto r = calibrateIntrinsics(charuco(), views, IntrinsicsOptions{}, "/data/imgs");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().str(), "/data/imgs:0:0: need at least 5 usable board views, found 2");
}

TEST(Intrinsics, MixedImageSizesAreRefused) {
  const BoardSpec board = charuco();
  const CameraModel cam = trueCamera();
  std::mt19937 rng(2);
  std::vector<BoardDetection> views;
  for (const auto& T : sampleBoardViews(board, cam, 5, 0.4, 0.6, 0.5, 5, rng)) {
    BoardDetection d;
    d.ok = true;
    d.width = 640;
    d.height = 480;
    d.image = "v" + std::to_string(views.size());
    for (int id = 0; id < board.cornerCount(); ++id) {
      d.ids.push_back(id);
      d.corners_px.push_back(*projectCorners(board, cam, T)[static_cast<std::size_t>(id)]);
    }
    views.push_back(d);
  }
  views[3].width = 1280;
  auto r = calibrateIntrinsics(board, views, IntrinsicsOptions{}, "imgs");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().str(), "v3:0:0: image is 1280x480, the others are 640x480");
}

TEST(Intrinsics, NonFiniteCornersAreRefused) {
  const BoardSpec board = charuco();
  const CameraModel cam = trueCamera();
  std::mt19937 rng(2);
  std::vector<BoardDetection> views;
  for (const auto& T : sampleBoardViews(board, cam, 6, 0.4, 0.6, 0.5, 5, rng)) {
    BoardDetection d;
    d.ok = true;
    d.width = 640;
    d.height = 480;
    d.image = "v" + std::to_string(views.size());
    for (int id = 0; id < board.cornerCount(); ++id) {
      d.ids.push_back(id);
      d.corners_px.push_back(*projectCorners(board, cam, T)[static_cast<std::size_t>(id)]);
    }
    views.push_back(d);
  }
  Eigen::Isometry3d T;
  double rms = 0;
  EXPECT_TRUE(boardPose(board, cam, views[4], &T, &rms));
  views[4].corners_px[7].y() = std::nan("");
  EXPECT_FALSE(boardPose(board, cam, views[4], &T, &rms));
  auto r = calibrateIntrinsics(board, views, IntrinsicsOptions{}, "imgs");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().str(), "v4:0:0: corner 7 is not finite or has an id outside the board");
  CameraModel nan_camera = cam;
  nan_camera.K(0, 2) = std::nan("");
  EXPECT_FALSE(boardPose(board, nan_camera, views[0], &T, &rms));
}

TEST(Intrinsics, CoveragePictureMarksTheCorners) {
  BoardDetection d;
  d.ok = true;
  d.corners_px = {{100, 50}, {600, 400}};
  BoardDetection skipped;
  skipped.corners_px = {{300, 300}};
  const Image8 img = coveragePicture(640, 480, {d, skipped});
  EXPECT_EQ(img.channels, 3);
  // background and grid are dark grey; corners are saturated colours
  auto bright = [&](int x, int y) { return std::max({img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)}) > 150; };
  EXPECT_TRUE(bright(100, 50));
  EXPECT_TRUE(bright(600, 400));
  EXPECT_FALSE(bright(300, 300));  // refused views are not drawn
  EXPECT_FALSE(bright(20, 20));
}

TEST(Intrinsics, BoardPoseFromADetection) {
  const BoardSpec board = charuco();
  const CameraModel cam = trueCamera();
  std::mt19937 rng(6);
  const auto T = sampleBoardViews(board, cam, 1, 0.5, 0.5, 0.5, 5, rng).at(0);
  const auto d = detectBoard(board, renderBoardView(BoardTexture(board), cam, T, SyntheticOptions{}), {});
  Eigen::Isometry3d got;
  double rms = 0;
  ASSERT_TRUE(boardPose(board, cam, d, &got, &rms));
  EXPECT_LT((got.translation() - T.translation()).norm(), 0.0005);
  EXPECT_LT(Eigen::AngleAxisd(got.linear().transpose() * T.linear()).angle(), 0.001);
  EXPECT_LT(rms, 0.1);
  BoardDetection none;
  EXPECT_FALSE(boardPose(board, cam, none, &got, &rms));
}

// the fisheye path (IPPE on undistorted corners, then LM through the model): exact on exact
// corners, including boards far off the axis where a pinhole PnP on the raw corners would fail,
// and within the detection error on rendered views
TEST(Intrinsics, BoardPoseThroughTheFisheyeModel) {
  const BoardSpec board = charuco();
  const CameraModel cam = fisheyeCamera();
  std::mt19937 rng(8);
  for (const auto& T : sampleBoardViews(board, cam, 12, 0.2, 0.6, 0.8, 5, rng)) {
    const BoardDetection exact = projectedDetection(board, cam, T);
    Eigen::Isometry3d got;
    double rms = 0;
    ASSERT_TRUE(boardPose(board, cam, exact, &got, &rms));
    // the corners pass through OpenCV's float points: exact to float rounding (1e-5 px)
    EXPECT_LT((got.translation() - T.translation()).norm(), 1e-6);
    EXPECT_LT(Eigen::AngleAxisd(got.linear().transpose() * T.linear()).angle(), 2e-6);
    EXPECT_LT(rms, 1e-4);
  }
  for (const auto& T : sampleBoardViews(board, cam, 3, 0.25, 0.3, 0.5, 5, rng)) {
    const auto d = detectBoard(board, renderBoardView(BoardTexture(board), cam, T, SyntheticOptions{}), {});
    ASSERT_TRUE(d.ok) << d.reason;
    Eigen::Isometry3d got;
    double rms = 0;
    ASSERT_TRUE(boardPose(board, cam, d, &got, &rms));
    EXPECT_LT((got.translation() - T.translation()).norm(), 0.002);
    EXPECT_LT(Eigen::AngleAxisd(got.linear().transpose() * T.linear()).angle(), 0.5 * M_PI / 180);
    EXPECT_LT(rms, 0.3);
  }
}

}  // namespace
}  // namespace tangent::calib
