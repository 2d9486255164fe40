#include "tangent/calib/handeye.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <cmath>
#include <cstdio>

#include "detail/yaml_util.hpp"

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

Eigen::Matrix3d projectToRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

// chordal mean of the rotations, mean of the translations
Eigen::Isometry3d averagePose(const std::vector<Eigen::Isometry3d>& poses) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const auto& p : poses) {
    sum += p.linear();
    t += p.translation();
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = projectToRotation(sum);
  out.translation() = t / static_cast<double>(poses.size());
  return out;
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
  out.linear() = projectToRotation(r);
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

std::variant<HandEyeResult, std::string> solveHandEye(HandEyeSetup setup,
                                                     const std::vector<Eigen::Isometry3d>& T_base_gripper,
                                                     const std::vector<Eigen::Isometry3d>& T_camera_board,
                                                     HandEyeMethod method) {
  if (T_base_gripper.size() != T_camera_board.size())
    return "robot poses (" + std::to_string(T_base_gripper.size()) + ") and board poses (" +
           std::to_string(T_camera_board.size()) + ") do not pair up";
  if (T_base_gripper.size() < 3)
    return "need at least 3 usable views with robot poses, found " + std::to_string(T_base_gripper.size());
  for (std::size_t i = 0; i < T_base_gripper.size(); ++i)
    if (!T_base_gripper[i].matrix().allFinite() || !T_camera_board[i].matrix().allFinite())
      return "view " + std::to_string(i) + " has a non-finite pose";
  if (std::string why = checkHandEyeMotion(T_base_gripper, setup); !why.empty()) return why;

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
    return std::string("hand-eye (") + toString(method) + ") failed: " + e.err;
  }
  if (!r.X.matrix().allFinite() || !r.Y.matrix().allFinite())
    return std::string("hand-eye (") + toString(method) + ") gave a non-finite result";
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
  using detail::matrixText;
  using detail::num;
  std::string out = "format: tangent/handeye\nversion: 1\nsetup: " + std::string(toString(c.setup)) +
                    "\nmethod: " + toString(c.method) + "\n";
  out += std::string(xName(c.setup)) + ": " + matrixText(c.X.matrix()) + "\n";
  out += std::string(yName(c.setup)) + ": " + matrixText(c.Y.matrix()) + "\n";
  // optional on read (a hand-written file may not know it): written only when known
  if (c.views > 0) out += "views: " + std::to_string(c.views) + "\n";
  out += "residuals: {rms_rotation_deg: " + num(c.rms_rotation_deg) + ", rms_translation_mm: " + num(c.rms_translation_mm) + "}\n";
  return out;
}

std::variant<HandEyeCalibration, FileError> parseHandEye(const std::string& text, const std::string& filename) {
  using namespace detail;
  return parseWith<HandEyeCalibration>(text, filename, [&](const YAML::Node& root) {
    checkHeader(root, "tangent/handeye");
    HandEyeCalibration c;
    const YAML::Node setup = need(root, "setup");
    const std::string s = scalar(setup, "setup");
    if (s == "eye-in-hand")
      c.setup = HandEyeSetup::kEyeInHand;
    else if (s == "eye-to-hand")
      c.setup = HandEyeSetup::kEyeToHand;
    else
      fail(setup, "setup", "unknown setup '" + s + "' (expected eye-in-hand or eye-to-hand)");
    if (const YAML::Node m = root["method"]; m.IsDefined() && !parseHandEyeMethod(scalar(m, "method"), &c.method))
      fail(m, "method", "unknown method '" + m.Scalar() + "'");
    c.X = transform(need(root, xName(c.setup)), xName(c.setup));
    c.Y = transform(need(root, yName(c.setup)), yName(c.setup));
    if (const YAML::Node v = root["views"]; v.IsDefined()) c.views = positiveInt(v, "views");
    return c;
  });
}

std::variant<HandEyeCalibration, FileError> readHandEye(const std::string& path) {
  auto text = detail::readFile(path);
  if (auto* e = std::get_if<FileError>(&text)) return *e;
  return parseHandEye(std::get<std::string>(text), path);
}

}  // namespace tangent::calib
