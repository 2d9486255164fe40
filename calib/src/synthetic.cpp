#include "tangent/calib/synthetic.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace tangent::calib {

namespace {

// board-plane point hit by the ray through normalised image point xy, nullopt if it misses
inline bool hitBoard(const Eigen::Isometry3d& T_board_camera, const Eigen::Vector2d& xy, Eigen::Vector2d* uv) {
  const Eigen::Vector3d d = T_board_camera.linear() * Eigen::Vector3d(xy.x(), xy.y(), 1.0);
  const Eigen::Vector3d& o = T_board_camera.translation();
  if (std::abs(d.z()) < 1e-12) return false;
  const double s = -o.z() / d.z();
  if (!(s > 0)) return false;
  *uv = Eigen::Vector2d(o.x() + s * d.x(), o.y() + s * d.y());
  return true;
}

}  // namespace

Image8 renderBoardView(const BoardTexture& board, const CameraModel& camera, const Eigen::Isometry3d& T_camera_board,
                       const SyntheticOptions& o) {
  const int W = camera.width, H = camera.height;
  const Eigen::Isometry3d T_board_camera = T_camera_board.inverse();
  // rays through every pixel corner (pixel (x, y) spans x +- 0.5), kept per thread for the
  // last camera: inverting the distortion dominates the cost and every view of one camera
  // shares them
  struct Rays {
    CameraModel camera;
    std::vector<Eigen::Vector2d> xy;
  };
  thread_local Rays rays;
  const int GW = W + 1;
  if (rays.xy.empty() || rays.camera.width != W || rays.camera.height != H || rays.camera.K != camera.K ||
      rays.camera.distortion != camera.distortion || rays.camera.distortion_model != camera.distortion_model) {
    rays.camera = camera;
    rays.xy.resize(static_cast<std::size_t>(GW) * (H + 1));
    for (int j = 0; j <= H; ++j)
      for (int i = 0; i <= W; ++i) rays.xy[static_cast<std::size_t>(j) * GW + i] = camera.undistortNormalized({i - 0.5, j - 0.5});
  }
  // footprint of every pixel corner on the board plane
  std::vector<Eigen::Vector2d> uv(rays.xy.size());
  std::vector<char> hit(uv.size());
  for (std::size_t k = 0; k < uv.size(); ++k) hit[k] = hitBoard(T_board_camera, rays.xy[k], &uv[k]);
  auto level = [&](float a) { return a < 0 ? o.background : o.black + (o.white - o.black) * a; };

  cv::Mat img(H, W, CV_32F);
  const int n = std::max(1, o.supersample);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t k00 = static_cast<std::size_t>(y) * GW + x, k10 = k00 + 1, k01 = k00 + GW, k11 = k01 + 1;
      double value = 0;
      if (hit[k00] && hit[k10] && hit[k01] && hit[k11]) {
        long c00, c10, c01, c11;
        const float a = board.albedo(uv[k00].x(), uv[k00].y(), &c00);
        board.albedo(uv[k10].x(), uv[k10].y(), &c10);
        board.albedo(uv[k01].x(), uv[k01].y(), &c01);
        board.albedo(uv[k11].x(), uv[k11].y(), &c11);
        if (c00 == c10 && c00 == c01 && c00 == c11) {
          // cells are convex, so a footprint with all corners in one cell lies inside it
          value = level(a);
        } else {
          // the footprint is smooth across one pixel: bilinear in the pixel is exact to
          // second order in the lens and perspective curvature
          for (int sy = 0; sy < n; ++sy)
            for (int sx = 0; sx < n; ++sx) {
              const double fx = (sx + 0.5) / n, fy = (sy + 0.5) / n;
              const Eigen::Vector2d p = (1 - fy) * ((1 - fx) * uv[k00] + fx * uv[k10]) + fy * ((1 - fx) * uv[k01] + fx * uv[k11]);
              value += level(board.albedo(p.x(), p.y()));
            }
          value /= n * n;
        }
      } else {
        // near the horizon of the plane (or off it): intersect every sample's ray, the rays
        // interpolated inside the pixel like the footprints above
        const auto& r = rays.xy;
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx) {
            const double fx = (sx + 0.5) / n, fy = (sy + 0.5) / n;
            const Eigen::Vector2d xy = (1 - fy) * ((1 - fx) * r[k00] + fx * r[k10]) + fy * ((1 - fx) * r[k01] + fx * r[k11]);
            Eigen::Vector2d p;
            value += hitBoard(T_board_camera, xy, &p) ? level(board.albedo(p.x(), p.y())) : o.background;
          }
        value /= n * n;
      }
      // uneven light: a linear gain ramp across the image
      const double ramp = ((x - W / 2.0) / W) * std::cos(o.light_angle_rad) + ((y - H / 2.0) / H) * std::sin(o.light_angle_rad);
      img.at<float>(y, x) = static_cast<float>(value * (1 + o.light_gradient * ramp));
    }
  if (o.blur_sigma_px > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), o.blur_sigma_px, o.blur_sigma_px, cv::BORDER_REFLECT);
  std::mt19937 rng(o.seed);
  // a zero standard deviation is outside normal_distribution's contract
  std::normal_distribution<float> noise(0.0f, static_cast<float>(std::max(o.noise_sigma, 1e-9)));
  Image8 out(W, H, 1);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float v = img.at<float>(y, x) + (o.noise_sigma > 0 ? noise(rng) : 0.0f);
      out.at(x, y) = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  return out;
}

std::vector<std::optional<Eigen::Vector2d>> projectCorners(const BoardSpec& board, const CameraModel& camera,
                                                          const Eigen::Isometry3d& T_camera_board) {
  std::vector<std::optional<Eigen::Vector2d>> out;
  for (int id = 0; id < board.cornerCount(); ++id) out.push_back(camera.project(T_camera_board * board.corner_board(id)));
  return out;
}

namespace {

Eigen::Matrix3d randomRotation(double sigma_rad, std::mt19937& rng) {
  if (!(sigma_rad > 0)) return Eigen::Matrix3d::Identity();
  std::normal_distribution<double> g(0.0, sigma_rad);
  const Eigen::Vector3d w(g(rng), g(rng), g(rng));
  if (w.norm() == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
}

bool sheetInside(const BoardSpec& board, const CameraModel& camera, const Eigen::Isometry3d& T_camera_board,
                 double margin_px) {
  const double b = board.borderM(), w = board.squares_x * board.square_size_m, h = board.squares_y * board.square_size_m;
  const double max_tan = camera.distortion_model == DistortionModel::kFisheye ? std::tan(65 * M_PI / 180) : 0.85;
  // the sheet's outline, densely, so barrel distortion cannot push an edge midpoint outside
  for (int k = 0; k <= 40; ++k) {
    const double t = k / 40.0;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(-b + t * (w + 2 * b), -b, 0), Eigen::Vector3d(-b + t * (w + 2 * b), h + b, 0),
                                     Eigen::Vector3d(-b, -b + t * (h + 2 * b), 0), Eigen::Vector3d(w + b, -b + t * (h + 2 * b), 0)}) {
      const Eigen::Vector3d pc = T_camera_board * p;
      if (pc.z() < 0.05) return false;
      // beyond the lens' useful field a plumb-bob polynomial folds back: stay within 40 deg of
      // the axis; a fisheye is made for the wide field, so its boards may reach 65 deg
      if (std::hypot(pc.x(), pc.y()) > max_tan * pc.z()) return false;
      const auto px = camera.project(pc);
      if (!px || px->x() < margin_px || px->y() < margin_px || px->x() > camera.width - 1 - margin_px ||
          px->y() > camera.height - 1 - margin_px)
        return false;
    }
  }
  return true;
}

}  // namespace

std::vector<Eigen::Isometry3d> sampleBoardViews(const BoardSpec& board, const CameraModel& camera, int count,
                                                double min_distance_m, double max_distance_m, double max_tilt_rad,
                                                double margin_px, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const Eigen::Vector3d centre_board(board.squares_x * board.square_size_m / 2, board.squares_y * board.square_size_m / 2, 0);
  std::vector<Eigen::Isometry3d> out;
  for (int attempt = 0; static_cast<int>(out.size()) < count && attempt < 200000; ++attempt) {
    // board facing the camera (board z along camera z), tilted about a random in-plane axis,
    // turned about its normal, centred on a random ray
    const double tilt = max_tilt_rad * std::sqrt(uni(rng)), axis = 2 * M_PI * uni(rng), spin = (uni(rng) - 0.5) * 0.8;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(axis), std::sin(axis), 0)).toRotationMatrix() *
                              Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const double dist = min_distance_m + (max_distance_m - min_distance_m) * uni(rng);
    const Eigen::Vector2d px(camera.width * (0.2 + 0.6 * uni(rng)), camera.height * (0.2 + 0.6 * uni(rng)));
    const Eigen::Vector2d xy = camera.undistortNormalized(px);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = Eigen::Vector3d(xy.x(), xy.y(), 1.0) * dist - R * centre_board;
    if (sheetInside(board, camera, T, margin_px)) out.push_back(T);
  }
  return out;
}

HandEyeScene makeHandEyeScene(const BoardSpec& board, const CameraModel& camera, bool eye_in_hand, int count,
                              std::mt19937& rng) {
  HandEyeScene s;
  s.eye_in_hand = eye_in_hand;
  // views tilted up to 35 degrees give the rotation diversity hand-eye needs
  s.T_camera_board = sampleBoardViews(board, camera, count, 0.35, 0.7, 35 * M_PI / 180, 10, rng);
  if (eye_in_hand) {
    // camera 6 cm off the flange axis, looking along the tool z, slightly rolled
    s.X.linear() = Eigen::AngleAxisd(0.12, Eigen::Vector3d(0.3, -0.2, 1).normalized()).toRotationMatrix();
    s.X.translation() = Eigen::Vector3d(0.06, -0.015, 0.045);
    // board flat on the table in front of the robot, its z pointing down into the table
    s.Y.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                   Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.Y.translation() = Eigen::Vector3d(0.55, -0.1, 0.0);
    for (const auto& T_camera_board : s.T_camera_board)
      s.T_base_gripper.push_back(s.Y * T_camera_board.inverse() * s.X.inverse());
  } else {
    // camera 1.3 m away looking back at the robot from the front, down by 30 degrees
    s.X.linear() = (Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(-M_PI / 2 - 0.52, Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
    s.X.translation() = Eigen::Vector3d(1.2, 0.1, 0.7);
    // board plate on the flange, 8 cm out, its face turned to the tool z
    s.Y.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.Y.translation() = Eigen::Vector3d(-0.1, -0.08, 0.08);
    for (const auto& T_camera_board : s.T_camera_board)
      s.T_base_gripper.push_back(s.X * T_camera_board * s.Y.inverse());
  }
  return s;
}

Eigen::Isometry3d perturbPose(const Eigen::Isometry3d& T, double rotation_sigma_rad, double translation_sigma_m,
                              std::mt19937& rng) {
  Eigen::Isometry3d out = T;
  out.linear() = T.linear() * randomRotation(rotation_sigma_rad, rng);
  if (translation_sigma_m > 0) {
    std::normal_distribution<double> g(0.0, translation_sigma_m);
    out.translation() += Eigen::Vector3d(g(rng), g(rng), g(rng));
  }
  return out;
}

namespace {
// camera at `eye` looking at `target`, image y as close to base -z (down) as possible
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();  // image right
  const Eigen::Vector3d y = z.cross(x);                                      // image down
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << x, y, z;
  T.translation() = eye;
  return T;
}
}  // namespace

MultiCameraScene makeMultiCameraScene(const BoardSpec& board, int cameras, int frames, std::mt19937& rng) {
  MultiCameraScene s;
  const Eigen::Vector3d focus(0.55, 0.0, 0.25);
  for (int c = 0; c < cameras; ++c) {
    // an arc of 70 degrees in front of the robot, 0.75 m from the work area, at 0.3-0.5 m height
    const double az = cameras == 1 ? 0.0 : (-35.0 + 70.0 * c / (cameras - 1)) * M_PI / 180;
    const Eigen::Vector3d eye = focus + Eigen::Vector3d(0.7 * std::cos(az), 0.7 * std::sin(az), 0.15 + 0.1 * (c % 2));
    s.T_base_camera.push_back(lookAt(eye, focus));
  }
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Eigen::Vector3d centre_board(board.squares_x * board.square_size_m / 2, board.squares_y * board.square_size_m / 2, 0);
  for (int f = 0; f < frames; ++f) {
    // the board faces the cameras' mean direction: board z (into the board) points away from them
    Eigen::Isometry3d facing = lookAt(focus + Eigen::Vector3d(0.7, 0, 0.2), focus);
    const Eigen::Matrix3d tilt =
        Eigen::AngleAxisd(25 * M_PI / 180 * uni(rng), Eigen::Vector3d::UnitX()).toRotationMatrix() *
        Eigen::AngleAxisd(25 * M_PI / 180 * uni(rng), Eigen::Vector3d::UnitY()).toRotationMatrix() *
        Eigen::AngleAxisd(0.3 * uni(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = facing.linear() * tilt;
    const Eigen::Vector3d where = focus + Eigen::Vector3d(0.08 * uni(rng), 0.1 * uni(rng), 0.06 * uni(rng));
    T.translation() = where - T.linear() * centre_board;
    s.T_base_board.push_back(T);
  }
  return s;
}

}  // namespace tangent::calib
