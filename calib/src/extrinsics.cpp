#include "tangent/calib/extrinsics.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <optional>
#include <utility>

#include "tangent/calib/intrinsics.hpp"
#include "tangent/calib/pose_math.hpp"

namespace tangent::calib {

namespace {

// left perturbation: exp(w) * R, t + v
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T, const double* d) {
  const Eigen::Vector3d w(d[0], d[1], d[2]);
  Eigen::Isometry3d out = T;
  if (w.norm() > 0) out.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * T.linear();
  out.translation() += Eigen::Vector3d(d[3], d[4], d[5]);
  return out;
}

struct Observation {
  int camera;
  int frame;  // index into the used frames
  Eigen::Vector3d p_board;
  Eigen::Vector2d px;
};

// a solver failure: no file involved, so no location
Diagnostic failure(std::string message) { return {"", 0, 0, "", std::move(message)}; }

}  // namespace

Result<ExtrinsicsResult> calibrateExtrinsics(const BoardSpec& board, const std::vector<CameraViews>& cameras,
                                             int reference, int min_shared_frames) {
  const int nc = static_cast<int>(cameras.size());
  if (nc < 2) return failure("need at least 2 cameras, got " + std::to_string(nc));
  if (reference < 0 || reference >= nc) return failure("reference camera index out of range");
  const std::size_t nf = cameras.front().detections.size();
  for (const auto& c : cameras) {
    if (c.detections.size() != nf)
      return failure("camera " + c.name + " has " + std::to_string(c.detections.size()) + " frames, camera " +
                     cameras.front().name + " has " + std::to_string(nf) +
                     ": frames must be taken by all cameras at once");
    if (const std::string why = c.camera.check(); !why.empty()) return failure("camera " + c.name + ": " + why);
  }
  // board pose per camera and frame
  std::vector<std::vector<std::optional<Eigen::Isometry3d>>> T_cb(static_cast<std::size_t>(nc),
                                                                  std::vector<std::optional<Eigen::Isometry3d>>(nf));
  for (int c = 0; c < nc; ++c)
    for (std::size_t f = 0; f < nf; ++f) {
      Eigen::Isometry3d T;
      double rms = 0;
      if (boardPose(board, cameras[static_cast<std::size_t>(c)].camera, cameras[static_cast<std::size_t>(c)].detections[f], &T, &rms))
        T_cb[static_cast<std::size_t>(c)][f] = T;
    }
  auto seen = [&](int c, std::size_t f) { return T_cb[static_cast<std::size_t>(c)][f].has_value(); };

  // chain outwards from the reference over shared frames
  std::vector<std::optional<Eigen::Isometry3d>> T_rc(static_cast<std::size_t>(nc));
  T_rc[static_cast<std::size_t>(reference)] = Eigen::Isometry3d::Identity();
  for (bool progress = true; progress;) {
    progress = false;
    for (int c = 0; c < nc; ++c) {
      if (T_rc[static_cast<std::size_t>(c)]) continue;
      std::vector<Eigen::Isometry3d> estimates;
      for (int k = 0; k < nc; ++k) {
        if (!T_rc[static_cast<std::size_t>(k)]) continue;
        for (std::size_t f = 0; f < nf; ++f)
          if (seen(c, f) && seen(k, f))
            estimates.push_back(*T_rc[static_cast<std::size_t>(k)] * *T_cb[static_cast<std::size_t>(k)][f] *
                                T_cb[static_cast<std::size_t>(c)][f]->inverse());
      }
      if (static_cast<int>(estimates.size()) >= min_shared_frames) {
        T_rc[static_cast<std::size_t>(c)] = averagePose(estimates);
        progress = true;
      }
    }
  }
  for (int c = 0; c < nc; ++c)
    if (!T_rc[static_cast<std::size_t>(c)]) {
      int shared = 0;
      for (std::size_t f = 0; f < nf; ++f) {
        bool other = false;
        for (int k = 0; k < nc; ++k) other = other || (k != c && seen(k, f));
        shared += seen(c, f) && other;
      }
      return failure("camera " + cameras[static_cast<std::size_t>(c)].name +
                     " sees the board together with the other cameras in " + std::to_string(shared) +
                     " frames; need at least " + std::to_string(min_shared_frames) + " (linked to the reference " +
                     cameras[static_cast<std::size_t>(reference)].name + ")");
    }

  // frames seen by two or more cameras, with their board pose in the reference frame
  std::vector<std::size_t> used;
  std::vector<Eigen::Isometry3d> T_rb;
  for (std::size_t f = 0; f < nf; ++f) {
    std::vector<Eigen::Isometry3d> est;
    for (int c = 0; c < nc; ++c)
      if (seen(c, f)) est.push_back(*T_rc[static_cast<std::size_t>(c)] * *T_cb[static_cast<std::size_t>(c)][f]);
    if (est.size() < 2) continue;
    used.push_back(f);
    T_rb.push_back(averagePose(est));
  }
  std::vector<Observation> obs;
  ExtrinsicsResult out;
  out.frames_seen.assign(static_cast<std::size_t>(nc), 0);
  for (std::size_t u = 0; u < used.size(); ++u)
    for (int c = 0; c < nc; ++c) {
      if (!seen(c, used[u])) continue;
      ++out.frames_seen[static_cast<std::size_t>(c)];
      const auto& d = cameras[static_cast<std::size_t>(c)].detections[used[u]];
      for (std::size_t k = 0; k < d.ids.size(); ++k)
        obs.push_back({c, static_cast<int>(u), board.corner_board(d.ids[k]), d.corners_px[k]});
    }

  // joint refinement: parameters are 6 per non-reference camera, then 6 per used frame
  std::vector<int> cam_param(static_cast<std::size_t>(nc), -1);
  int np = 0;
  for (int c = 0; c < nc; ++c)
    if (c != reference) {
      cam_param[static_cast<std::size_t>(c)] = np;
      np += 6;
    }
  const int frame_base = np;
  np += 6 * static_cast<int>(used.size());
  std::vector<Eigen::Isometry3d> cams(static_cast<std::size_t>(nc));
  for (int c = 0; c < nc; ++c) cams[static_cast<std::size_t>(c)] = *T_rc[static_cast<std::size_t>(c)];
  // residual of one observation under the current poses (behind the camera: a large, finite error)
  auto residual = [&](const Observation& o, const Eigen::Isometry3d& T_rc_, const Eigen::Isometry3d& T_rb_) {
    const auto px = cameras[static_cast<std::size_t>(o.camera)].camera.project(T_rc_.inverse() * (T_rb_ * o.p_board));
    return px ? Eigen::Vector2d(*px - o.px) : Eigen::Vector2d(1e3, 1e3);
  };
  auto cost = [&](const std::vector<Eigen::Isometry3d>& cs, const std::vector<Eigen::Isometry3d>& bs) {
    double s = 0;
    for (const auto& o : obs)
      s += residual(o, cs[static_cast<std::size_t>(o.camera)], bs[static_cast<std::size_t>(o.frame)]).squaredNorm();
    return s;
  };
  double lambda = 1e-3, current = cost(cams, T_rb);
  for (int it = 0; it < 50; ++it) {
    Eigen::MatrixXd JtJ = Eigen::MatrixXd::Zero(np, np);
    Eigen::VectorXd Jtr = Eigen::VectorXd::Zero(np);
    constexpr double h = 1e-7;
    for (const auto& o : obs) {
      // each residual depends on its camera's 6 parameters (if not the reference) and its frame's
      const auto& Tc = cams[static_cast<std::size_t>(o.camera)];
      const auto& Tb = T_rb[static_cast<std::size_t>(o.frame)];
      const Eigen::Vector2d r0 = residual(o, Tc, Tb);
      Eigen::Matrix<double, 2, 12> J = Eigen::Matrix<double, 2, 12>::Zero();
      int idx[12];
      int n = 0;
      const int cp = cam_param[static_cast<std::size_t>(o.camera)];
      for (int k = 0; k < 6; ++k) {
        double d[6] = {0, 0, 0, 0, 0, 0};
        d[k] = h;
        if (cp >= 0) {
          J.col(n) = (residual(o, perturbed(Tc, d), Tb) - r0) / h;
          idx[n++] = cp + k;
        }
      }
      for (int k = 0; k < 6; ++k) {
        double d[6] = {0, 0, 0, 0, 0, 0};
        d[k] = h;
        J.col(n) = (residual(o, Tc, perturbed(Tb, d)) - r0) / h;
        idx[n++] = frame_base + 6 * o.frame + k;
      }
      for (int a = 0; a < n; ++a) {
        Jtr[idx[a]] += J.col(a).dot(r0);
        for (int b = 0; b < n; ++b) JtJ(idx[a], idx[b]) += J.col(a).dot(J.col(b));
      }
    }
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-9);
      const Eigen::VectorXd step = -A.ldlt().solve(Jtr);
      if (!step.allFinite()) break;
      std::vector<Eigen::Isometry3d> cs = cams, bs = T_rb;
      for (int c = 0; c < nc; ++c)
        if (cam_param[static_cast<std::size_t>(c)] >= 0)
          cs[static_cast<std::size_t>(c)] = perturbed(cams[static_cast<std::size_t>(c)], step.data() + cam_param[static_cast<std::size_t>(c)]);
      for (std::size_t u = 0; u < used.size(); ++u) bs[u] = perturbed(T_rb[u], step.data() + frame_base + 6 * u);
      const double next = cost(cs, bs);
      if (next < current) {
        const double gain = current - next;
        cams = cs;
        T_rb = bs;
        current = next;
        lambda = std::max(lambda / 10, 1e-12);
        improved = true;
        if (gain < 1e-12 * current) it = 1000;  // converged
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  out.T_reference_camera = cams;
  out.frames_used = static_cast<int>(used.size());
  std::vector<double> sum(static_cast<std::size_t>(nc), 0.0);
  std::vector<int> count(static_cast<std::size_t>(nc), 0);
  for (const auto& o : obs) {
    sum[static_cast<std::size_t>(o.camera)] +=
        residual(o, cams[static_cast<std::size_t>(o.camera)], T_rb[static_cast<std::size_t>(o.frame)]).squaredNorm();
    ++count[static_cast<std::size_t>(o.camera)];
  }
  for (int c = 0; c < nc; ++c)
    out.rms_px.push_back(count[static_cast<std::size_t>(c)] ? std::sqrt(sum[static_cast<std::size_t>(c)] / count[static_cast<std::size_t>(c)]) : 0.0);
  return out;
}

}  // namespace tangent::calib
