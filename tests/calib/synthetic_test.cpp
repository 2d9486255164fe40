#include "tangent/calib/synthetic.hpp"

#include <gtest/gtest.h>

#include <random>

#include "calib_fixture.hpp"

namespace tangent::calib {
namespace {

// the renderer's pixels are area averages: a board edge on a pixel boundary is sharp, one half
// way across a pixel gives the mean of black and white
TEST(Synthetic, PixelsAreAreaAverages) {
  CameraModel cam;
  cam.width = 40;
  cam.height = 40;
  cam.K << 100, 0, 19.5, 0, 100, 19.5, 0, 0, 1;  // 1 mm per pixel at 0.1 m
  BoardSpec b = testing::chessboard();
  b.square_size_m = 0.004;  // 4 px squares at 0.1 m
  const BoardTexture tex(b);
  SyntheticOptions o;
  o.black = 0;
  o.white = 200;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // square (0, 0) black from x = 0; put x = 0 on the boundary between pixels 9 and 10
  T.translation() = Eigen::Vector3d(-0.0100, -0.0100, 0.1);
  const Image8 img = renderBoardView(tex, cam, T, o);
  EXPECT_EQ(img.at(10, 11), 0);    // inside the black square
  EXPECT_EQ(img.at(9, 11), 200);   // white border
  T.translation().x() += 0.0005;   // half a pixel: the edge splits pixel 10
  const Image8 half = renderBoardView(tex, cam, T, o);
  EXPECT_NEAR(half.at(10, 11), 100, 1);
}

TEST(Synthetic, NoiseBlurAndLightAreSeededAndApplied) {
  const BoardSpec b = testing::charuco();
  const CameraModel cam = testing::trueCamera();
  std::mt19937 rng(1);
  const auto T = sampleBoardViews(b, cam, 1, 0.5, 0.5, 0.3, 5, rng).at(0);
  const BoardTexture tex(b);
  SyntheticOptions o;
  const Image8 clean = renderBoardView(tex, cam, T, o);
  o.noise_sigma = 3;
  o.seed = 9;
  const Image8 noisy = renderBoardView(tex, cam, T, o), again = renderBoardView(tex, cam, T, o);
  EXPECT_EQ(noisy.pixels, again.pixels);
  double sum = 0, sq = 0;
  for (std::size_t i = 0; i < clean.pixels.size(); ++i) {
    const double d = double(noisy.pixels[i]) - clean.pixels[i];
    sum += d;
    sq += d * d;
  }
  const double n = static_cast<double>(clean.pixels.size());
  EXPECT_NEAR(sum / n, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(sq / n), 3.0, 0.15);
  o.noise_sigma = 0;
  o.light_gradient = 0.4;
  const Image8 lit = renderBoardView(tex, cam, T, o);
  EXPECT_LT(lit.at(0, 240), clean.at(0, 240));  // background darker on the left
  EXPECT_GT(lit.at(639, 240), clean.at(639, 240));
}

TEST(Synthetic, SampledViewsKeepTheSheetInTheImage) {
  const BoardSpec b = testing::charuco();
  const CameraModel cam = testing::trueCamera();
  std::mt19937 rng(4);
  const auto views = sampleBoardViews(b, cam, 20, 0.35, 0.75, 0.7, 5, rng);
  ASSERT_EQ(views.size(), 20u);
  for (const auto& T : views) {
    EXPECT_GT(T.translation().z(), 0.2);
    for (const auto& p : projectCorners(b, cam, T)) {
      ASSERT_TRUE(p.has_value());
      EXPECT_GT(p->x(), 5);
      EXPECT_LT(p->x(), 634);
    }
  }
}

TEST(Synthetic, HandEyeScenesCloseTheirChains) {
  std::mt19937 rng(2);
  for (bool in_hand : {true, false}) {
    const HandEyeScene s = makeHandEyeScene(testing::charuco(), testing::trueCamera(), in_hand, 6, rng);
    ASSERT_EQ(s.T_base_gripper.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
      const Eigen::Isometry3d chain = in_hand ? s.T_base_gripper[i] * s.X * s.T_camera_board[i]
                                              : s.T_base_gripper[i].inverse() * s.X * s.T_camera_board[i];
      EXPECT_TRUE(chain.isApprox(s.Y, 1e-12));
    }
  }
}

TEST(Synthetic, PerturbedPosesHaveTheRequestedSpread) {
  std::mt19937 rng(8);
  const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  double sq = 0;
  for (int i = 0; i < 2000; ++i) sq += perturbPose(T, 0, 0.001, rng).translation().squaredNorm();
  EXPECT_NEAR(std::sqrt(sq / 2000 / 3), 0.001, 0.00005);
  EXPECT_TRUE(perturbPose(T, 0, 0, rng).isApprox(T));
}

}  // namespace
}  // namespace tangent::calib
