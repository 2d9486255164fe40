#include "tangent/calib/extrinsics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "calib_fixture.hpp"
#include "tangent/calib/handeye.hpp"
#include "tangent/calib/synthetic.hpp"

namespace tangent::calib {
namespace {

using ::testing::HasSubstr;

std::vector<CameraViews> renderViews(const MultiCameraScene& s, const BoardSpec& board, std::vector<CameraModel> models) {
  const BoardTexture tex(board);
  std::vector<CameraViews> out;
  for (std::size_t c = 0; c < s.T_base_camera.size(); ++c) {
    CameraViews v;
    v.name = "cam" + std::to_string(c);
    v.camera = models[c];
    for (std::size_t f = 0; f < s.T_base_board.size(); ++f) {
      SyntheticOptions o;
      o.noise_sigma = 2;
      o.blur_sigma_px = 0.6;
      o.light_gradient = 0.3;
      o.seed = static_cast<unsigned>(1000 * c + f);
      const Eigen::Isometry3d T_camera_board = s.T_base_camera[c].inverse() * s.T_base_board[f];
      v.detections.push_back(detectBoard(board, renderBoardView(tex, models[c], T_camera_board, o), DetectOptions{}));
    }
    out.push_back(std::move(v));
  }
  return out;
}

TEST(Extrinsics, ThreeCamerasWithinTwoMillimetresAndAFifthOfADegree) {
  const BoardSpec board = testing::charuco();
  std::mt19937 rng(31);
  const MultiCameraScene s = makeMultiCameraScene(board, 3, 12, rng);
  // three different lenses
  std::vector<CameraModel> models(3, testing::trueCamera());
  models[1].K(0, 0) = 640;
  models[1].K(1, 1) = 641;
  models[1].distortion = {0.05, -0.02, 0, 0, 0};
  models[2].K(0, 2) = 310;
  models[2].distortion = {-0.2, 0.1, -0.0005, 0.0007, 0};
  const auto views = renderViews(s, board, models);
  for (const auto& v : views) {
    int ok = 0;
    for (const auto& d : v.detections) ok += d.ok;
    EXPECT_GE(ok, 10) << v.name;
  }
  auto r = calibrateExtrinsics(board, views, 0);
  ASSERT_TRUE(r) << r.message();
  const auto& e = *r;
  for (int c = 1; c < 3; ++c) {
    const Eigen::Isometry3d truth = s.T_base_camera[0].inverse() * s.T_base_camera[static_cast<std::size_t>(c)];
    const double rot = rotationDifferenceDeg(truth, e.T_reference_camera[static_cast<std::size_t>(c)]);
    const double trans = translationDifferenceMm(truth, e.T_reference_camera[static_cast<std::size_t>(c)]);
    std::printf("cam%d: %.4f deg %.3f mm, rms %.3f px over %d frames\n", c, rot, trans, e.rms_px[static_cast<std::size_t>(c)],
                e.frames_seen[static_cast<std::size_t>(c)]);
    EXPECT_LT(rot, 0.2);
    EXPECT_LT(trans, 2.0);
    EXPECT_LT(e.rms_px[static_cast<std::size_t>(c)], 0.3);
  }
}

TEST(Extrinsics, ACameraThatNeverSharesAViewIsNamed) {
  const BoardSpec board = testing::charuco();
  std::mt19937 rng(32);
  const MultiCameraScene s = makeMultiCameraScene(board, 2, 4, rng);
  auto views = renderViews(s, board, {testing::trueCamera(), testing::trueCamera()});
  for (auto& d : views[1].detections) d.ok = false;
  auto r = calibrateExtrinsics(board, views, 0);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().file, "");
  EXPECT_EQ(r.error().line, 0);
  EXPECT_EQ(r.error().str(),
            "camera cam1 sees the board together with the other cameras in 0 frames; need at least 3 (linked to the "
            "reference cam0)");
}

TEST(Extrinsics, FramesMustBeSimultaneous) {
  std::vector<CameraViews> views(2);
  views[0].name = "a";
  views[1].name = "b";
  views[0].camera = views[1].camera = testing::trueCamera();
  views[0].detections.resize(3);
  views[1].detections.resize(2);
  auto r = calibrateExtrinsics(testing::charuco(), views, 0);
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error().str(), HasSubstr("camera b has 2 frames, camera a has 3"));
}

}  // namespace
}  // namespace tangent::calib
