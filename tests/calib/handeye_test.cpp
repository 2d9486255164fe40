#include "tangent/calib/handeye.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "calib_fixture.hpp"
#include "tangent/calib/detection.hpp"
#include "tangent/calib/intrinsics.hpp"
#include "tangent/calib/synthetic.hpp"

namespace tangent::calib {
namespace {

using ::testing::HasSubstr;

// a solver failure is about no file: Diagnostic::str() is then just the message
void expectNoLocation(const Diagnostic& d) {
  EXPECT_EQ(d.file, "");
  EXPECT_EQ(d.line, 0);
  EXPECT_EQ(d.column, 0);
}

struct Views {
  HandEyeScene scene;
  std::vector<Eigen::Isometry3d> T_camera_board;  // measured: detection + PnP on rendered images
};

// 16 rendered, noisy views of a ChArUco board per setup, detected and solved with PnP (true K)
const Views& rendered(HandEyeSetup setup) {
  static std::map<HandEyeSetup, Views> cache;
  auto it = cache.find(setup);
  if (it != cache.end()) return it->second;
  const BoardSpec board = testing::charuco();
  const CameraModel cam = testing::trueCamera();
  std::mt19937 rng(setup == HandEyeSetup::kEyeInHand ? 21 : 22);
  Views v;
  v.scene = makeHandEyeScene(board, cam, setup == HandEyeSetup::kEyeInHand, 16, rng);
  const BoardTexture tex(board);
  for (std::size_t i = 0; i < v.scene.T_camera_board.size(); ++i) {
    SyntheticOptions o;
    o.noise_sigma = 2;
    o.blur_sigma_px = 0.6;
    o.light_gradient = 0.3;
    o.seed = 500 + static_cast<unsigned>(i);
    const auto det = detectBoard(board, renderBoardView(tex, cam, v.scene.T_camera_board[i], o), DetectOptions{});
    EXPECT_TRUE(det.ok) << det.reason;
    Eigen::Isometry3d T;
    double rms = 0;
    EXPECT_TRUE(boardPose(board, cam, det, &T, &rms));
    v.T_camera_board.push_back(T);
  }
  return cache.emplace(setup, std::move(v)).first->second;
}

HandEyeResult solved(HandEyeSetup setup, const std::vector<Eigen::Isometry3d>& T_base_gripper,
                     const std::vector<Eigen::Isometry3d>& T_camera_board, HandEyeMethod method) {
  auto r = solveHandEye(setup, T_base_gripper, T_camera_board, method);
  if (!r) ADD_FAILURE() << toString(method) << ": " << r.message();
  return r ? *r : HandEyeResult{};
}

class EveryMethod : public ::testing::TestWithParam<std::tuple<HandEyeSetup, HandEyeMethod>> {};

TEST_P(EveryMethod, ExactPosesGiveTheExactTransform) {
  const auto [setup, method] = GetParam();
  std::mt19937 rng(5);
  const HandEyeScene s = makeHandEyeScene(testing::charuco(), testing::trueCamera(), setup == HandEyeSetup::kEyeInHand, 12, rng);
  const HandEyeResult r = solved(setup, s.T_base_gripper, s.T_camera_board, method);
  EXPECT_LT(rotationDifferenceDeg(r.X, s.X), 1e-6);
  EXPECT_LT(translationDifferenceMm(r.X, s.X), 1e-5);
  EXPECT_LT(rotationDifferenceDeg(r.Y, s.Y), 1e-6);
  EXPECT_LT(translationDifferenceMm(r.Y, s.Y), 1e-5);
  EXPECT_LT(r.max_translation_mm, 1e-5);
}

// From rendered images (one process renders once, then every method is scored):
// - exact robot poses: within 1 mm and 0.1 deg;
// - robot pose noise of 1 mm and 0.1 deg per axis, 16 views: within 0.3 deg and 4 mm, except
//   Li's linear AX = ZB solution (no re-weighting of the rotation constraints): 8 mm.
class FromImages : public ::testing::TestWithParam<HandEyeSetup> {};

TEST_P(FromImages, EveryMethodWithinBounds) {
  const HandEyeSetup setup = GetParam();
  const Views& v = rendered(setup);
  std::mt19937 rng(77);
  std::vector<Eigen::Isometry3d> noisy;
  for (const auto& T : v.scene.T_base_gripper) noisy.push_back(perturbPose(T, 0.1 * M_PI / 180, 0.001, rng));
  for (HandEyeMethod method : allHandEyeMethods()) {
    SCOPED_TRACE(toString(method));
    const HandEyeResult exact = solved(setup, v.scene.T_base_gripper, v.T_camera_board, method);
    double rot = rotationDifferenceDeg(exact.X, v.scene.X), trans = translationDifferenceMm(exact.X, v.scene.X);
    std::printf("%s %-10s exact robot poses: X error %.4f deg %.3f mm; residual rms %.4f deg %.3f mm\n", toString(setup),
                toString(method), rot, trans, exact.rms_rotation_deg, exact.rms_translation_mm);
    EXPECT_LT(rot, 0.1);
    EXPECT_LT(trans, 1.0);
    const HandEyeResult r = solved(setup, noisy, v.T_camera_board, method);
    rot = rotationDifferenceDeg(r.X, v.scene.X);
    trans = translationDifferenceMm(r.X, v.scene.X);
    std::printf("%s %-10s noisy robot poses: X error %.4f deg %.3f mm; residual rms %.4f deg %.3f mm\n", toString(setup),
                toString(method), rot, trans, r.rms_rotation_deg, r.rms_translation_mm);
    EXPECT_LT(rot, 0.3);
    EXPECT_LT(trans, method == HandEyeMethod::kLi ? 8.0 : 4.0);
    // the residuals see the injected noise
    EXPECT_GT(r.rms_translation_mm, 0.5);
  }
}

INSTANTIATE_TEST_SUITE_P(HandEye, FromImages, ::testing::Values(HandEyeSetup::kEyeInHand, HandEyeSetup::kEyeToHand),
                         [](const auto& p) { return p.param == HandEyeSetup::kEyeInHand ? "eye_in_hand" : "eye_to_hand"; });

INSTANTIATE_TEST_SUITE_P(HandEye, EveryMethod,
                         ::testing::Combine(::testing::Values(HandEyeSetup::kEyeInHand, HandEyeSetup::kEyeToHand),
                                            ::testing::ValuesIn(allHandEyeMethods())),
                         [](const auto& p) {
                           std::string name = std::string(toString(std::get<0>(p.param))) + "_" +
                                              toString(std::get<1>(p.param));
                           for (auto& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

TEST(HandEye, PureTranslationsAreRefused) {
  std::vector<Eigen::Isometry3d> gripper, board;
  for (int i = 0; i < 6; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.4 + 0.05 * i, 0.02 * (i % 3), 0.3);
    gripper.push_back(T);
    board.push_back(T);
  }
  auto r = solveHandEye(HandEyeSetup::kEyeInHand, gripper, board, HandEyeMethod::kTsai);
  ASSERT_FALSE(r);
  expectNoLocation(r.error());
  EXPECT_THAT(r.error().str(), HasSubstr("degenerate robot motion: the gripper barely rotates"));
}

TEST(HandEye, RotationsAboutOneAxisAreRefused) {
  std::vector<Eigen::Isometry3d> gripper, board;
  for (int i = 0; i < 6; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.4, 0.1 * i, 0.3);
    gripper.push_back(T);
    board.push_back(T);
  }
  for (auto setup : {HandEyeSetup::kEyeInHand, HandEyeSetup::kEyeToHand}) {
    auto r = solveHandEye(setup, gripper, board, HandEyeMethod::kPark);
    ASSERT_FALSE(r);
    EXPECT_THAT(r.error().str(), HasSubstr("about the same axis"));
  }
}

TEST(HandEye, TooFewOrUnpairedViewsAreRefused) {
  std::mt19937 rng(3);
  const HandEyeScene s = makeHandEyeScene(testing::charuco(), testing::trueCamera(), true, 4, rng);
  auto two = solveHandEye(HandEyeSetup::kEyeInHand, {s.T_base_gripper[0], s.T_base_gripper[1]},
                          {s.T_camera_board[0], s.T_camera_board[1]}, HandEyeMethod::kPark);
  ASSERT_FALSE(two);
  expectNoLocation(two.error());
  EXPECT_EQ(two.error().str(), "need at least 3 usable views with robot poses, found 2");
  auto unpaired = solveHandEye(HandEyeSetup::kEyeInHand, s.T_base_gripper, {s.T_camera_board[0]}, HandEyeMethod::kPark);
  ASSERT_FALSE(unpaired);
  EXPECT_THAT(unpaired.error().str(), HasSubstr("do not pair up"));
}

TEST(HandEye, NonFinitePosesAreRefused) {
  std::mt19937 rng(3);
  HandEyeScene s = makeHandEyeScene(testing::charuco(), testing::trueCamera(), true, 5, rng);
  s.T_base_gripper[2].translation().x() = std::nan("");
  auto r = solveHandEye(HandEyeSetup::kEyeInHand, s.T_base_gripper, s.T_camera_board, HandEyeMethod::kPark);
  ASSERT_FALSE(r);
  expectNoLocation(r.error());
  EXPECT_EQ(r.error().str(), "view 2 has a non-finite pose");
}

TEST(HandEye, MethodNamesRoundTrip) {
  for (auto m : allHandEyeMethods()) {
    HandEyeMethod back{};
    ASSERT_TRUE(parseHandEyeMethod(toString(m), &back));
    EXPECT_EQ(back, m);
  }
  HandEyeMethod m{};
  EXPECT_FALSE(parseHandEyeMethod("all", &m));
}

TEST(HandEye, ResultFileRoundTripsAndRejectsBadInput) {
  HandEyeCalibration c;
  c.setup = HandEyeSetup::kEyeToHand;
  c.method = HandEyeMethod::kShah;
  c.X.linear() = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.2, 1, -0.4).normalized()).toRotationMatrix();
  c.X.translation() = Eigen::Vector3d(1.2, 0.1, 0.7);
  c.views = 14;
  const std::string text = writeHandEye(c);
  EXPECT_THAT(text, HasSubstr("T_base_camera: [["));
  EXPECT_THAT(text, HasSubstr("T_gripper_board: [["));
  auto back = parseHandEye(text, "h.yaml");
  ASSERT_TRUE(back) << back.message();
  const auto& b = *back;
  EXPECT_EQ(b.setup, HandEyeSetup::kEyeToHand);
  EXPECT_EQ(b.method, HandEyeMethod::kShah);
  EXPECT_TRUE(b.X.isApprox(c.X, 1e-15));
  EXPECT_EQ(b.views, 14);
  auto wrong = parseHandEye("format: tangent/handeye\nversion: 1\nsetup: eye-in-hand\nT_base_camera: [[1]]\n", "h.yaml");
  ASSERT_FALSE(wrong);
  // every problem, in document order: both transforms of the eye-in-hand setup are missing
  ASSERT_EQ(wrong.errors().size(), 2u) << wrong.message();
  EXPECT_EQ(wrong.errors()[0].str(), "h.yaml:1:1: T_gripper_camera: missing required key");
  EXPECT_EQ(wrong.errors()[1].str(), "h.yaml:1:1: T_base_board: missing required key");
  auto setup = parseHandEye("format: tangent/handeye\nversion: 1\nsetup: on-the-wall\n", "h.yaml");
  ASSERT_FALSE(setup);
  EXPECT_THAT(setup.error().str(), HasSubstr("h.yaml:3:8: setup: unknown setup 'on-the-wall'"));
  auto version = parseHandEye("format: tangent/handeye\nversion: 3\nsetup: eye-in-hand\n", "h.yaml");
  ASSERT_FALSE(version);
  EXPECT_EQ(version.error().str(), "h.yaml:2:10: version: unsupported version 3 (this build reads tangent/handeye version 1)");
  auto rotation = parseHandEye(
      "format: tangent/handeye\nversion: 1\nsetup: eye-to-hand\n"
      "T_base_camera: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 0], [0, 0, 0, 1]]\n"
      "T_gripper_board: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\nviews: 0\n",
      "h.yaml");
  ASSERT_FALSE(rotation);
  ASSERT_EQ(rotation.errors().size(), 2u) << rotation.message();
  EXPECT_EQ(rotation.errors()[0].str(), "h.yaml:4:16: T_base_camera: not a rotation: det = -1 (must be +1)");
  EXPECT_EQ(rotation.errors()[1].str(), "h.yaml:6:8: views: expected a positive integer (at most 1000000), got 0");
}

}  // namespace
}  // namespace tangent::calib
