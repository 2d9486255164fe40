#include "tangent/calib/intrinsics.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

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

std::variant<IntrinsicsResult, FileError> calibrateIntrinsics(const BoardSpec& board,
                                                              const std::vector<BoardDetection>& views,
                                                              const IntrinsicsOptions& options,
                                                              const std::string& source) {
  std::vector<const BoardDetection*> usable;
  for (const auto& v : views)
    if (v.ok) usable.push_back(&v);
  const int needed = std::max(3, options.min_views);
  if (static_cast<int>(usable.size()) < needed)
    return FileError{source, 0, 0, "", "need at least " + std::to_string(needed) + " usable board views, found " +
                                           std::to_string(usable.size())};
  const int W = usable.front()->width, H = usable.front()->height;
  for (const auto* v : usable) {
    if (v->ids.size() != v->corners_px.size())
      return FileError{v->image, 0, 0, "", "detection has " + std::to_string(v->ids.size()) + " ids but " +
                                               std::to_string(v->corners_px.size()) + " corners"};
    for (std::size_t k = 0; k < v->ids.size(); ++k)
      if (!v->corners_px[k].allFinite() || v->ids[k] < 0 || v->ids[k] >= board.cornerCount())
        return FileError{v->image, 0, 0, "", "corner " + std::to_string(k) + " is not finite or has an id outside the board"};
  }
  for (const auto* v : usable)
    if (v->width != W || v->height != H)
      return FileError{v->image, 0, 0, "", "image is " + std::to_string(v->width) + "x" + std::to_string(v->height) +
                                               ", the others are " + std::to_string(W) + "x" + std::to_string(H)};
  std::vector<std::vector<cv::Point3f>> object(usable.size());
  std::vector<std::vector<cv::Point2f>> image(usable.size());
  for (std::size_t i = 0; i < usable.size(); ++i) toCv(board, *usable[i], &object[i], &image[i]);

  cv::Mat K, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  int flags = 0;
  if (options.fix_k3) flags |= cv::CALIB_FIX_K3;
  if (options.fix_tangential) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  double rms_px = 0;
  try {
    rms_px = cv::calibrateCamera(object, image, cv::Size(W, H), K, dist, rvecs, tvecs, flags,
                                 cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  } catch (const cv::Exception& e) {
    return FileError{source, 0, 0, "", std::string("calibration failed: ") + e.err};
  }
  IntrinsicsResult out;
  out.rms_px = rms_px;
  CameraModel& cam = out.camera;
  cam.width = W;
  cam.height = H;
  cv::cv2eigen(K, cam.K);
  cam.distortion_model = DistortionModel::kPlumbBob;
  for (int k = 0; k < 5 && k < static_cast<int>(dist.total()); ++k) cam.distortion[static_cast<std::size_t>(k)] = dist.at<double>(k);
  if (const std::string why = cam.check(); !why.empty() || !std::isfinite(rms_px))
    return FileError{source, 0, 0, "", "calibration diverged (" + (why.empty() ? std::string("non-finite error") : why) +
                                           "); add views with the board tilted and in the image corners"};
  for (std::size_t i = 0; i < usable.size(); ++i) {
    std::vector<cv::Point2f> projected;
    cv::projectPoints(object[i], rvecs[i], tvecs[i], K, dist, projected);
    out.views.push_back({usable[i]->image, static_cast<int>(object[i].size()), rms(projected, image[i]),
                         fromRvecTvec(rvecs[i], tvecs[i])});
  }
  return out;
}

bool boardPose(const BoardSpec& board, const CameraModel& camera, const BoardDetection& view,
               Eigen::Isometry3d* T_camera_board, double* rms_px) {
  if (!view.ok || view.ids.size() < 4 || view.ids.size() != view.corners_px.size() || !camera.check().empty()) return false;
  for (std::size_t k = 0; k < view.ids.size(); ++k)
    if (!view.corners_px[k].allFinite() || view.ids[k] < 0 || view.ids[k] >= board.cornerCount()) return false;
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  toCv(board, view, &object, &image);
  const cv::Mat K = cameraMatrix(camera), dist = distCoeffs(camera);
  cv::Mat rvec, tvec;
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
