#include "tangent/calib/detection.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "calib_fixture.hpp"
#include "tangent/calib/synthetic.hpp"

namespace tangent::calib {
namespace {

using ::testing::HasSubstr;

Eigen::Isometry3d frontal(const BoardSpec& b, double distance_m, double turn_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(turn_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d centre(b.squares_x * b.square_size_m / 2, b.squares_y * b.square_size_m / 2, 0);
  T.translation() = Eigen::Vector3d(0, 0, distance_m) - T.linear() * centre;
  return T;
}

double maxError(const BoardSpec& b, const BoardDetection& d, const Eigen::Isometry3d& T) {
  const auto truth = projectCorners(b, testing::trueCamera(), T);
  double worst = 0;
  for (std::size_t k = 0; k < d.ids.size(); ++k)
    worst = std::max(worst, (d.corners_px[k] - *truth[static_cast<std::size_t>(d.ids[k])]).norm());
  return worst;
}

TEST(Detection, FindsEveryCorner) {
  for (const BoardSpec& b : {testing::charuco(), testing::chessboard()}) {
    const Eigen::Isometry3d T = frontal(b, 0.5, 0.2);
    const auto d = detectBoard(b, renderBoardView(BoardTexture(b), testing::trueCamera(), T, SyntheticOptions{}), {});
    ASSERT_TRUE(d.ok) << d.reason;
    EXPECT_EQ(static_cast<int>(d.ids.size()), b.cornerCount());
    EXPECT_LT(maxError(b, d, T), 0.2) << toString(b.type);
    EXPECT_GT(d.edge_width_px, 1.0);
    EXPECT_LT(d.edge_width_px, 3.0);
  }
}

// upside down, a chessboard's corners come back in reverse order unless its colours are checked
TEST(Detection, ChessboardOrderFollowsTheBoardNotTheImage) {
  const BoardSpec b = testing::chessboard();
  for (double turn : {0.0, M_PI / 2 + 0.2, M_PI, -M_PI / 2 - 0.3}) {
    const Eigen::Isometry3d T = frontal(b, 0.5, turn);
    const auto d = detectBoard(b, renderBoardView(BoardTexture(b), testing::trueCamera(), T, SyntheticOptions{}), {});
    ASSERT_TRUE(d.ok) << d.reason;
    EXPECT_LT(maxError(b, d, T), 0.2) << "turned " << turn;
  }
}

TEST(Detection, PartlyVisibleCharucoKeepsItsIds) {
  const BoardSpec b = testing::charuco();
  Eigen::Isometry3d T = frontal(b, 0.45, 0.0);
  T.translation().x() += 0.18;  // the right part leaves the image
  const auto d = detectBoard(b, renderBoardView(BoardTexture(b), testing::trueCamera(), T, SyntheticOptions{}), {});
  ASSERT_TRUE(d.ok) << d.reason;
  EXPECT_LT(static_cast<int>(d.ids.size()), b.cornerCount());
  EXPECT_GE(static_cast<int>(d.ids.size()), 8);
  EXPECT_LT(maxError(b, d, T), 0.15);
}

TEST(Detection, BlurredImagesAreRefusedWithTheEdgeWidth) {
  const BoardSpec b = testing::charuco();
  SyntheticOptions o;
  o.blur_sigma_px = 2.2;
  const auto d = detectBoard(b, renderBoardView(BoardTexture(b), testing::trueCamera(), frontal(b, 0.4, 0.1), o), {});
  EXPECT_FALSE(d.ok);
  EXPECT_THAT(d.reason, HasSubstr("too blurred (edge width "));
  EXPECT_THAT(d.reason, HasSubstr(" px > 4.0)"));
  EXPECT_GT(d.edge_width_px, 4.0);
}

TEST(Detection, NoBoardIsSaidSo) {
  for (const BoardSpec& b : {testing::charuco(), testing::chessboard()}) {
    Image8 grey(640, 480, 1, 128);
    const auto d = detectBoard(b, grey, {}, "grey.png");
    EXPECT_FALSE(d.ok);
    EXPECT_EQ(d.image, "grey.png");
    EXPECT_THAT(d.reason, HasSubstr("board not found"));
  }
  EXPECT_EQ(detectBoard(testing::charuco(), Image8(4, 4, 3), {}).reason, "not a grey image");
}

TEST(Detection, TooFewCornersAreRefused) {
  const BoardSpec b = testing::charuco();
  DetectOptions o;
  o.min_corners = 60;
  const auto d = detectBoard(b, renderBoardView(BoardTexture(b), testing::trueCamera(), frontal(b, 0.5, 0), SyntheticOptions{}), o);
  EXPECT_FALSE(d.ok);
  EXPECT_EQ(d.reason, "only 48 board corners found (need 60)");
}

}  // namespace
}  // namespace tangent::calib
