#include "tangent/calib/intrinsics.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace tangent::calib {

namespace {

void toCv(const BoardSpec& board, const BoardDetection& v, std::vector<cv::Point3f>* object, std::vector<cv::Point2f>* image) {
  for (std::size_t k = 0; k < v.ids.size(); ++k) {
    const Eigen::Vector3d p = board.corner_board(v.ids[k]);
    object->emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f);
    image->emplace_back(static_cast<float>(v.corners_px[k].x()), static_cast<float>(v.corners_px[k].y()));
  }
}

Eigen::Isometry3d fromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d Re;
  cv::cv2eigen(R, Re);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Re;
  T.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return T;
}

cv::Mat cameraMatrix(const CameraModel& c) {
  cv::Mat K;
  cv::eigen2cv(c.K, K);
  return K;
}

cv::Mat distCoeffs(const CameraModel& c) {
  return (cv::Mat_<double>(1, 5) << c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3], c.distortion[4]);
}

double rms(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  double sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const cv::Point2f d = a[k] - b[k];
    sum += d.x * d.x + d.y * d.y;
  }
  return a.empty() ? 0 : std::sqrt(sum / static_cast<double>(a.size()));
}

}  // namespace

Result<IntrinsicsResult> calibrateIntrinsics(const BoardSpec& board, const std::vector<BoardDetection>& views,
                                             const IntrinsicsOptions& options, const std::string& source) {
  std::vector<const BoardDetection*> usable;
  for (const auto& v : views)
    if (v.ok) usable.push_back(&v);
  const int needed = std::max(3, options.min_views);
  if (static_cast<int>(usable.size()) < needed)
    return Diagnostic{source, 0, 0, "", "need at least " + std::to_string(needed) + " usable board views, found " +
                                           std::to_string(usable.size())};
  const int W = usable.front()->width, H = usable.front()->height;
  for (const auto* v : usable) {
    if (v->ids.size() != v->corners_px.size())
      return Diagnostic{v->image, 0, 0, "", "detection has " + std::to_string(v->ids.size()) + " ids but " +
                                               std::to_string(v->corners_px.size()) + " corners"};
    for (std::size_t k = 0; k < v->ids.size(); ++k)
      if (!v->corners_px[k].allFinite() || v->ids[k] < 0 || v->ids[k] >= board.cornerCount())
        return Diagnostic{v->image, 0, 0, "", "corner " + std::to_string(k) + " is not finite or has an id outside the board"};
  }
  for (const auto* v : usable)
    if (v->width != W || v->height != H)
      return Diagnostic{v->image, 0, 0, "", "image is " + std::to_string(v->width) + "x" + std::to_string(v->height) +
                                               ", the others are " + std::to_string(W) + "x" + std::to_string(H)};
  std::vector<std::vector<cv::Point3f>> object(usable.size());
  std::vector<std::vector<cv::Point2f>> image(usable.size());
  for (std::size_t i = 0; i < usable.size(); ++i) toCv(board, *usable[i], &object[i], &image[i]);

  if (options.model == DistortionModel::kNone)
    return Diagnostic{source, 0, 0, "", "choose a distortion model to estimate (plumb_bob or fisheye)"};
  const bool fisheye = options.model == DistortionModel::kFisheye;
  if (fisheye && options.fix_tangential)
    return Diagnostic{source, 0, 0, "", "the fisheye model has no tangential terms to fix"};
  cv::Mat K, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12);
  double rms_px = 0;
  try {
    if (fisheye) {
      // fisheye::calibrate wants double precision views and an explicit skew-free K
      int flags = cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW;
      if (options.fix_k3) flags |= cv::fisheye::CALIB_FIX_K3 | cv::fisheye::CALIB_FIX_K4;
      std::vector<std::vector<cv::Point3d>> object_d(object.size());
      std::vector<std::vector<cv::Point2d>> image_d(image.size());
      for (std::size_t i = 0; i < object.size(); ++i) {
        object_d[i].assign(object[i].begin(), object[i].end());
        image_d[i].assign(image[i].begin(), image[i].end());
      }
      cv::fisheye::calibrate(object_d, image_d, cv::Size(W, H), K, dist, rvecs, tvecs, flags, criteria);
    } else {
      int flags = 0;
      if (options.fix_k3) flags |= cv::CALIB_FIX_K3;
      if (options.fix_tangential) flags |= cv::CALIB_ZERO_TANGENT_DIST;
      rms_px = cv::calibrateCamera(object, image, cv::Size(W, H), K, dist, rvecs, tvecs, flags, criteria);
    }
  } catch (const cv::Exception& e) {
    return Diagnostic{source, 0, 0, "", std::string("calibration failed: ") + e.err};
  }
  IntrinsicsResult out;
  CameraModel& cam = out.camera;
  cam.width = W;
  cam.height = H;
  cv::cv2eigen(K, cam.K);
  cam.distortion_model = options.model;
  const int n_coeffs = cam.coefficientCount();
  for (int k = 0; k < n_coeffs && k < static_cast<int>(dist.total()); ++k)
    cam.distortion[static_cast<std::size_t>(k)] = dist.at<double>(k);
  double sum_sq = 0;
  std::size_t corners = 0;
  for (std::size_t i = 0; i < usable.size() && rvecs.size() == usable.size(); ++i) {
    std::vector<cv::Point2f> projected;
    if (fisheye)
      cv::fisheye::projectPoints(object[i], projected, rvecs[i], tvecs[i], K, dist);
    else
      cv::projectPoints(object[i], rvecs[i], tvecs[i], K, dist, projected);
    const double view_rms = rms(projected, image[i]);
    sum_sq += view_rms * view_rms * static_cast<double>(object[i].size());
    corners += object[i].size();
    out.views.push_back({usable[i]->image, static_cast<int>(object[i].size()), view_rms, fromRvecTvec(rvecs[i], tvecs[i])});
  }
  // calibrateCamera's figure is sqrt(mean squared error over all corners); fisheye::calibrate
  // returns no error, so the same figure is computed from the views
  out.rms_px = fisheye ? (corners ? std::sqrt(sum_sq / static_cast<double>(corners)) : std::nan("")) : rms_px;
  if (const std::string why = cam.check(); !why.empty() || !std::isfinite(out.rms_px))
    return Diagnostic{source, 0, 0, "", "calibration diverged (" + (why.empty() ? std::string("non-finite error") : why) +
                                           "); add views with the board tilted and in the image corners"};
  return out;
}

namespace {

// Levenberg-Marquardt on the pixel reprojection error through `camera.project`, for models
// OpenCV's PnP refinement does not know (the fisheye). Pose update: R <- exp(w) R, t <- t + v;
// the Jacobian by central differences (the model is smooth and the problem has six unknowns).
bool refinePoseLm(const CameraModel& camera, const std::vector<Eigen::Vector3d>& object,
                  const std::vector<Eigen::Vector2d>& image, Eigen::Isometry3d* T) {
  const std::size_t n = object.size();
  auto residuals = [&](const Eigen::Isometry3d& pose, Eigen::VectorXd* r) {
    r->resize(static_cast<Eigen::Index>(2 * n));
    for (std::size_t k = 0; k < n; ++k) {
      const auto px = camera.project(pose * object[k]);
      if (!px || !px->allFinite()) return false;
      r->segment<2>(static_cast<Eigen::Index>(2 * k)) = *px - image[k];
    }
    return true;
  };
  auto apply = [](const Eigen::Isometry3d& pose, const Eigen::Matrix<double, 6, 1>& d) {
    Eigen::Isometry3d out = pose;
    const Eigen::Vector3d w = d.head<3>();
    if (w.norm() > 0) out.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * pose.linear();
    out.translation() += d.tail<3>();
    return out;
  };
  Eigen::VectorXd r, rp, rm;
  if (!residuals(*T, &r)) return false;
  double cost = r.squaredNorm(), lambda = 1e-3;
  Eigen::MatrixXd J(static_cast<Eigen::Index>(2 * n), 6);
  for (int it = 0; it < 100; ++it) {
    for (int j = 0; j < 6; ++j) {
      Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
      d[j] = 1e-7;
      if (!residuals(apply(*T, d), &rp) || !residuals(apply(*T, -d), &rm)) return false;
      J.col(j) = (rp - rm) / 2e-7;
    }
    const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
    const Eigen::Matrix<double, 6, 1> g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-12);
      const Eigen::Matrix<double, 6, 1> step = A.ldlt().solve(-g);
      const Eigen::Isometry3d candidate = apply(*T, step);
      if (residuals(candidate, &rp) && rp.squaredNorm() < cost) {
        const double gain = cost - rp.squaredNorm();
        *T = candidate;
        r = rp;
        cost = rp.squaredNorm();
        lambda = std::max(lambda / 10, 1e-12);
        improved = true;
        if (gain < 1e-14 * std::max(1.0, cost) || step.norm() < 1e-12) return true;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) return true;  // at a minimum to rounding
  }
  return true;
}

}  // namespace

bool boardPose(const BoardSpec& board, const CameraModel& camera, const BoardDetection& view,
               Eigen::Isometry3d* T_camera_board, double* rms_px) {
  if (!view.ok || view.ids.size() < 4 || view.ids.size() != view.corners_px.size() || !camera.check().empty()) return false;
  for (std::size_t k = 0; k < view.ids.size(); ++k)
    if (!view.corners_px[k].allFinite() || view.ids[k] < 0 || view.ids[k] >= board.cornerCount()) return false;
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  toCv(board, view, &object, &image);
  cv::Mat rvec, tvec;
  if (camera.distortion_model != DistortionModel::kFisheye) {
    const cv::Mat K = cameraMatrix(camera), dist = distCoeffs(camera);
    try {
      // a planar target: IPPE gives the start, Levenberg-Marquardt the refinement
      if (!cv::solvePnP(object, image, K, dist, rvec, tvec, false, cv::SOLVEPNP_IPPE)) return false;
      cv::solvePnPRefineLM(object, image, K, dist, rvec, tvec,
                           cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-12));
    } catch (const cv::Exception&) {
      return false;
    }
    std::vector<cv::Point2f> projected;
    cv::projectPoints(object, rvec, tvec, K, dist, projected);
    *rms_px = rms(projected, image);
    *T_camera_board = fromRvecTvec(rvec, tvec);
    return T_camera_board->matrix().allFinite() && std::isfinite(*rms_px);
  }
  // fisheye: IPPE on the undistorted (normalised) corners, then the refinement in pixels through
  // the model, so the fit weights corners as the detector measured them
  std::vector<cv::Point2f> normalised;
  for (const auto& p : image) {
    const Eigen::Vector2d xy = camera.undistortNormalized({p.x, p.y});
    if (!xy.allFinite()) return false;
    normalised.emplace_back(static_cast<float>(xy.x()), static_cast<float>(xy.y()));
  }
  try {
    if (!cv::solvePnP(object, normalised, cv::Mat::eye(3, 3, CV_64F), cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE))
      return false;
  } catch (const cv::Exception&) {
    return false;
  }
  Eigen::Isometry3d T = fromRvecTvec(rvec, tvec);
  std::vector<Eigen::Vector3d> object_e;
  std::vector<Eigen::Vector2d> image_e;
  for (std::size_t k = 0; k < object.size(); ++k) {
    object_e.emplace_back(object[k].x, object[k].y, object[k].z);
    image_e.emplace_back(image[k].x, image[k].y);
  }
  if (!refinePoseLm(camera, object_e, image_e, &T)) return false;
  double sum = 0;
  for (std::size_t k = 0; k < object_e.size(); ++k) {
    const auto px = camera.project(T * object_e[k]);
    if (!px) return false;
    sum += (*px - image_e[k]).squaredNorm();
  }
  *rms_px = std::sqrt(sum / static_cast<double>(object_e.size()));
  *T_camera_board = T;
  return T.matrix().allFinite() && std::isfinite(*rms_px);
}

Image8 coveragePicture(int width, int height, const std::vector<BoardDetection>& views) {
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(40, 40, 40));
  // a grid in tenths of the image, so coverage can be read off
  for (int k = 1; k < 10; ++k) {
    cv::line(img, {width * k / 10, 0}, {width * k / 10, height - 1}, cv::Scalar(70, 70, 70), 1);
    cv::line(img, {0, height * k / 10}, {width - 1, height * k / 10}, cv::Scalar(70, 70, 70), 1);
  }
  const int radius = std::max(2, std::min(width, height) / 250);
  int index = 0;
  for (const auto& v : views) {
    if (!v.ok) continue;
    // evenly spread hues, full saturation (HSV -> RGB)
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((index * 47) % 180, 255, 255)), rgb;
    cv::cvtColor(hsv, rgb, cv::COLOR_HSV2RGB);
    const cv::Vec3b c = rgb.at<cv::Vec3b>(0, 0);
    for (const auto& p : v.corners_px)
      cv::circle(img, cv::Point(cvRound(p.x()), cvRound(p.y())), radius, cv::Scalar(c[0], c[1], c[2]), cv::FILLED, cv::LINE_AA);
    ++index;
  }
  Image8 out(width, height, 3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int ch = 0; ch < 3; ++ch) out.at(x, y, ch) = img.at<cv::Vec3b>(y, x)[ch];
  return out;
}

}  // namespace tangent::calib
