#include "tangent/calib/handeye.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <utility>

#include "detail/yaml_util.hpp"
#include "tangent/calib/pose_math.hpp"
#include "tangent/core/yaml_writer.hpp"

namespace tangent::calib {

const char* toString(HandEyeSetup setup) { return setup == HandEyeSetup::kEyeInHand ? "eye-in-hand" : "eye-to-hand"; }

namespace {
struct MethodName {
  HandEyeMethod method;
  const char* name;
};
constexpr MethodName kMethods[] = {{HandEyeMethod::kTsai, "tsai"},       {HandEyeMethod::kPark, "park"},
                                   {HandEyeMethod::kHoraud, "horaud"},   {HandEyeMethod::kAndreff, "andreff"},
                                   {HandEyeMethod::kDaniilidis, "daniilidis"}, {HandEyeMethod::kShah, "shah"},
                                   {HandEyeMethod::kLi, "li"}};
}  // namespace

const char* toString(HandEyeMethod method) {
  for (const auto& m : kMethods)
    if (m.method == method) return m.name;
  return "?";
}

bool parseHandEyeMethod(const std::string& name, HandEyeMethod* method) {
  for (const auto& m : kMethods)
    if (name == m.name) {
      *method = m.method;
      return true;
    }
  return false;
}

std::vector<HandEyeMethod> allHandEyeMethods() {
  std::vector<HandEyeMethod> out;
  for (const auto& m : kMethods) out.push_back(m.method);
  return out;
}

double rotationDifferenceDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / M_PI;
}

double translationDifferenceMm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() * 1000;
}

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void split(const std::vector<Eigen::Isometry3d>& poses, std::vector<cv::Mat>* R, std::vector<cv::Mat>* t) {
  for (const auto& p : poses) {
    cv::Mat r, tt;
    cv::eigen2cv(Eigen::Matrix3d(p.linear()), r);
    cv::eigen2cv(Eigen::Vector3d(p.translation()), tt);
    R->push_back(r);
    t->push_back(tt);
  }
}

Eigen::Isometry3d join(const cv::Mat& R, const cv::Mat& t) {
  Eigen::Matrix3d r;
  Eigen::Vector3d tt;
  cv::cv2eigen(R, r);
  cv::cv2eigen(t, tt);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = nearestRotation(r);
  out.translation() = tt;
  return out;
}

std::vector<Eigen::Isometry3d> inverses(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<Eigen::Isometry3d> out;
  for (const auto& p : poses) out.push_back(p.inverse());
  return out;
}

}  // namespace

std::string checkHandEyeMotion(const std::vector<Eigen::Isometry3d>& T_base_gripper, HandEyeSetup setup) {
  // the motions the solver sees: gripper motion in the gripper frame (eye-in-hand) or in the
  // base frame (eye-to-hand, where the solver is given the inverse poses)
  const auto poses = setup == HandEyeSetup::kEyeInHand ? T_base_gripper : inverses(T_base_gripper);
  double largest_deg = 0;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < poses.size(); ++i)
    for (std::size_t j = i + 1; j < poses.size(); ++j) {
      const Eigen::AngleAxisd a(poses[i].linear().transpose() * poses[j].linear());
      const double deg = a.angle() * 180 / M_PI;
      largest_deg = std::max(largest_deg, deg);
      if (deg > 1.0) scatter += a.axis() * a.axis().transpose();
    }
  if (largest_deg < 2.0)
    return "degenerate robot motion: the gripper barely rotates between poses (largest rotation " +
           fmt("%.2f", largest_deg) +
           " deg); hand-eye needs rotations of 10 deg or more about at least two different axes";
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const double second = eig.eigenvalues()(1) / eig.eigenvalues()(2);
  // axes within ~5 degrees of one line: the translation along it is unobservable
  if (second < 0.0076)
    return "degenerate robot motion: every rotation between poses is about the same axis; hand-eye needs "
           "rotations about at least two different axes (tilt the gripper, not only turn the wrist)";
  return {};
}

namespace {
// a solver failure: no file involved, so no location
Diagnostic failure(std::string message) { return {"", 0, 0, "", std::move(message)}; }
}  // namespace

Result<HandEyeResult> solveHandEye(HandEyeSetup setup, const std::vector<Eigen::Isometry3d>& T_base_gripper,
                                   const std::vector<Eigen::Isometry3d>& T_camera_board, HandEyeMethod method) {
  if (T_base_gripper.size() != T_camera_board.size())
    return failure("robot poses (" + std::to_string(T_base_gripper.size()) + ") and board poses (" +
                   std::to_string(T_camera_board.size()) + ") do not pair up");
  if (T_base_gripper.size() < 3)
    return failure("need at least 3 usable views with robot poses, found " + std::to_string(T_base_gripper.size()));
  for (std::size_t i = 0; i < T_base_gripper.size(); ++i)
    if (!T_base_gripper[i].matrix().allFinite() || !T_camera_board[i].matrix().allFinite())
      return failure("view " + std::to_string(i) + " has a non-finite pose");
  if (std::string why = checkHandEyeMotion(T_base_gripper, setup); !why.empty()) return failure(std::move(why));

  const bool in_hand = setup == HandEyeSetup::kEyeInHand;
  // the eye-to-hand chain has the eye-in-hand form with the inverse robot poses
  const std::vector<Eigen::Isometry3d> motion = in_hand ? T_base_gripper : inverses(T_base_gripper);
  HandEyeResult r;
  r.method = method;
  try {
    if (method == HandEyeMethod::kShah || method == HandEyeMethod::kLi) {
      // calibrateRobotWorldHandEye solves T_c_w(i) = T_c_g * T_g_b(i) * T_b_w. Eye-in-hand:
      // c = camera, w = board. Eye-to-hand: c = board, w = camera (invert the views).
      std::vector<cv::Mat> Rw, tw, Rb, tb;
      split(in_hand ? T_camera_board : inverses(T_camera_board), &Rw, &tw);
      split(inverses(T_base_gripper), &Rb, &tb);
      cv::Mat R_base2world, t_base2world, R_gripper2cam, t_gripper2cam;
      cv::calibrateRobotWorldHandEye(Rw, tw, Rb, tb, R_base2world, t_base2world, R_gripper2cam, t_gripper2cam,
                                     method == HandEyeMethod::kShah ? cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH
                                                                    : cv::CALIB_ROBOT_WORLD_HAND_EYE_LI);
      const Eigen::Isometry3d T_w_b = join(R_base2world, t_base2world);  // world <- base
      const Eigen::Isometry3d T_c_g = join(R_gripper2cam, t_gripper2cam);  // cam <- gripper
      if (in_hand) {
        r.X = T_c_g.inverse();  // T_gripper_camera
        r.Y = T_w_b.inverse();  // T_base_board
      } else {
        r.X = T_w_b.inverse();  // T_base_camera
        r.Y = T_c_g.inverse();  // T_gripper_board
      }
    } else {
      std::vector<cv::Mat> Rg, tg, Rt, tt;
      split(motion, &Rg, &tg);
      split(T_camera_board, &Rt, &tt);
      const cv::HandEyeCalibrationMethod m = method == HandEyeMethod::kTsai      ? cv::CALIB_HAND_EYE_TSAI
                                             : method == HandEyeMethod::kPark    ? cv::CALIB_HAND_EYE_PARK
                                             : method == HandEyeMethod::kHoraud  ? cv::CALIB_HAND_EYE_HORAUD
                                             : method == HandEyeMethod::kAndreff ? cv::CALIB_HAND_EYE_ANDREFF
                                                                                 : cv::CALIB_HAND_EYE_DANIILIDIS;
      cv::Mat R, t;
      cv::calibrateHandEye(Rg, tg, Rt, tt, R, t, m);
      r.X = join(R, t);
      std::vector<Eigen::Isometry3d> Ys;
      for (std::size_t i = 0; i < motion.size(); ++i) Ys.push_back(motion[i] * r.X * T_camera_board[i]);
      r.Y = averagePose(Ys);
    }
  } catch (const cv::Exception& e) {
    return failure(std::string("hand-eye (") + toString(method) + ") failed: " + e.err);
  }
  if (!r.X.matrix().allFinite() || !r.Y.matrix().allFinite())
    return failure(std::string("hand-eye (") + toString(method) + ") gave a non-finite result");
  double sr = 0, st = 0;
  for (std::size_t i = 0; i < motion.size(); ++i) {
    const Eigen::Isometry3d Yi = motion[i] * r.X * T_camera_board[i];
    r.rotation_deg.push_back(rotationDifferenceDeg(r.Y, Yi));
    r.translation_mm.push_back(translationDifferenceMm(r.Y, Yi));
    sr += r.rotation_deg.back() * r.rotation_deg.back();
    st += r.translation_mm.back() * r.translation_mm.back();
    r.max_rotation_deg = std::max(r.max_rotation_deg, r.rotation_deg.back());
    r.max_translation_mm = std::max(r.max_translation_mm, r.translation_mm.back());
  }
  r.rms_rotation_deg = std::sqrt(sr / static_cast<double>(motion.size()));
  r.rms_translation_mm = std::sqrt(st / static_cast<double>(motion.size()));
  return r;
}

MethodSpread methodSpread(const std::vector<HandEyeResult>& results) {
  MethodSpread s;
  for (std::size_t i = 0; i < results.size(); ++i)
    for (std::size_t j = i + 1; j < results.size(); ++j) {
      s.rotation_deg = std::max(s.rotation_deg, rotationDifferenceDeg(results[i].X, results[j].X));
      s.translation_mm = std::max(s.translation_mm, translationDifferenceMm(results[i].X, results[j].X));
    }
  return s;
}

namespace {
const char* xName(HandEyeSetup s) { return s == HandEyeSetup::kEyeInHand ? "T_gripper_camera" : "T_base_camera"; }
const char* yName(HandEyeSetup s) { return s == HandEyeSetup::kEyeInHand ? "T_base_board" : "T_gripper_board"; }
}  // namespace

std::string writeHandEye(const HandEyeCalibration& c) {
  using tangent::detail::yamlMatrix;
  using tangent::detail::yamlNumber;
  std::string out = "format: tangent/handeye\nversion: 1\nsetup: " + std::string(toString(c.setup)) +
                    "\nmethod: " + toString(c.method) + "\n";
  out += std::string(xName(c.setup)) + ": " + yamlMatrix(c.X.matrix()) + "\n";
  out += std::string(yName(c.setup)) + ": " + yamlMatrix(c.Y.matrix()) + "\n";
  // optional on read (a hand-written file may not know it): written only when known
  if (c.views > 0) out += "views: " + std::to_string(c.views) + "\n";
  out += "residuals: {rms_rotation_deg: " + yamlNumber(c.rms_rotation_deg) +
         ", rms_translation_mm: " + yamlNumber(c.rms_translation_mm) + "}\n";
  return out;
}

Result<HandEyeCalibration> parseHandEye(const std::string& text, const std::string& filename) {
  using detail::YamlNode;
  Diagnostics errors;
  detail::YamlReader r(filename, &errors);
  const auto root = r.parse(text);
  if (!root) return errors;
  r.header(*root, "tangent/handeye", 1);
  HandEyeCalibration c;
  const YamlNode setup = r.required(*root, "setup");
  bool setup_known = false;
  if (const auto s = r.string(setup)) {
    setup_known = *s == "eye-in-hand" || *s == "eye-to-hand";
    if (setup_known)
      c.setup = *s == "eye-in-hand" ? HandEyeSetup::kEyeInHand : HandEyeSetup::kEyeToHand;
    else
      r.error(setup, "unknown setup '" + *s + "' (expected eye-in-hand or eye-to-hand)");
  }
  if (const YamlNode m = r.optional(*root, "method"); m.node.IsDefined())
    if (const auto name = r.string(m); name && !parseHandEyeMethod(*name, &c.method))
      r.error(m, "unknown method '" + *name + "'");
  // the transforms' keys depend on the setup: without a known setup there is nothing to look for
  if (setup_known) {
    if (const auto X = r.transform(r.required(*root, xName(c.setup)))) c.X = *X;
    if (const auto Y = r.transform(r.required(*root, yName(c.setup)))) c.Y = *Y;
  }
  if (const YamlNode v = r.optional(*root, "views"); v.node.IsDefined())
    if (const auto n = detail::positiveInt(r, v)) c.views = *n;
  if (!errors.empty()) return errors;
  return c;
}

Result<HandEyeCalibration> readHandEye(const std::string& path) { return tangent::detail::parseFile(path, parseHandEye); }

}  // namespace tangent::calib
