#include "tangent/perception/report.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

namespace tangent::perception {
namespace {

// corner i has bit 0 = +x, bit 1 = +y, bit 2 = +z half-size along the box axes
std::array<Eigen::Vector3d, 8> boxCorners(const OrientedBox& box) {
  std::array<Eigen::Vector3d, 8> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sign((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    corners[static_cast<std::size_t>(i)] = box.center_base + box.R_base_box * sign.cwiseProduct(box.size_m / 2);
  }
  return corners;
}

// distinct, stable colours per id (golden-angle hue steps), as BGR for OpenCV
cv::Scalar idColour(std::uint32_t id) {
  const double hue = std::fmod(static_cast<double>(id) * 137.508, 360.0);
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue / 2, 220, 255));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const auto c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

cv::Mat baseImage(const View& view) {
  if (view.rgb && view.rgb->width == view.depth.width && view.rgb->height == view.depth.height) {
    cv::Mat rgb(view.rgb->height, view.rgb->width, CV_8UC3, const_cast<std::uint8_t*>(view.rgb->rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    return bgr;
  }
  // depth colour map over the measured range; missing pixels black
  cv::Mat depth(view.depth.height, view.depth.width, CV_32F, const_cast<float*>(view.depth.depth_m.data()));
  double lo = 0, hi = 0;
  cv::Mat valid = depth > 0;
  cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, valid);
  cv::Mat scaled;
  depth.convertTo(scaled, CV_8U, hi > lo ? 255.0 / (hi - lo) : 1.0, hi > lo ? -255.0 * lo / (hi - lo) : 0.0);
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), ~valid);
  return colour;
}

void drawMaskOutlines(cv::Mat* image, const InstanceMask& mask) {
  cv::Mat ids(mask.height, mask.width, CV_32S, const_cast<std::uint32_t*>(mask.ids.data()));
  std::vector<std::uint32_t> seen(mask.ids.begin(), mask.ids.end());
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  for (std::uint32_t id : seen) {
    if (id == 0) continue;
    cv::Mat binary = ids == static_cast<int>(id);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(*image, contours, -1, idColour(id), 2, cv::LINE_AA);
  }
}

// Box edges are projected in short pieces, so that lens distortion bends them as it bends the
// image and an edge crossing behind the camera is cut where it leaves the view.
void drawBox(cv::Mat* image, const calib::CameraModel& camera, const BoxFit& fit) {
  static constexpr int kEdges[12][2] = {{0, 1}, {1, 3}, {3, 2}, {2, 0}, {4, 5}, {5, 7},
                                        {7, 6}, {6, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  const auto corners = boxCorners(fit.box);
  const Eigen::Isometry3d T_camera_base = camera.T_base_camera.inverse();
  const cv::Scalar colour = idColour(fit.id);
  // a box from the visual hull (no usable depth) is dashed: it bounds where the object can be,
  // not where its surface was measured
  const bool dashed = fit.source.method == constraints::BoxSourceMethod::kHull;
  for (const auto& e : kEdges) {
    const Eigen::Vector3d a = T_camera_base * corners[static_cast<std::size_t>(e[0])];
    const Eigen::Vector3d b = T_camera_base * corners[static_cast<std::size_t>(e[1])];
    constexpr int kPieces = 16;
    std::optional<Eigen::Vector2d> prev = camera.project(a);
    for (int k = 1; k <= kPieces; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(k) / kPieces);
      const auto next = p.z() > 0.01 ? camera.project(p) : std::nullopt;
      if (prev && next && (!dashed || k % 2 == 1))
        cv::line(*image, cv::Point2d(prev->x(), prev->y()), cv::Point2d(next->x(), next->y()), colour, 2,
                 cv::LINE_AA);
      prev = next;
    }
  }
  const Eigen::Vector3d c = T_camera_base * fit.box.center_base;
  if (c.z() > 0.01) {
    if (const auto px = camera.project(c))
      cv::putText(*image, dashed ? fit.name + " (hull)" : fit.name, cv::Point2d(px->x(), px->y()), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                  cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  }
}

std::string safeName(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '_';
  return s;
}

// Binary little-endian PLY: coloured points (clouds), then the boxes and the table patch as
// triangles; viewers (MeshLab, CloudCompare, Open3D) show both.
Diagnostics writePly(const std::string& path, const SceneResult& result) {
  struct Vertex {
    float x, y, z;
    std::uint8_t r, g, b;
  };
  std::vector<Vertex> vertices;
  std::vector<std::array<int, 3>> faces;
  auto colourOf = [](std::uint32_t id) {
    const cv::Scalar c = idColour(id);
    return std::array<std::uint8_t, 3>{static_cast<std::uint8_t>(c[2]), static_cast<std::uint8_t>(c[1]),
                                       static_cast<std::uint8_t>(c[0])};
  };
  auto add = [&](const Eigen::Vector3d& p, const std::array<std::uint8_t, 3>& c) {
    vertices.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), c[0],
                        c[1], c[2]});
    return static_cast<int>(vertices.size() - 1);
  };
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& cloud : result.clouds) {
    const auto c = colourOf(cloud.id);
    for (Eigen::Index i = 0; i < cloud.points_base.cols(); ++i) {
      add(cloud.points_base.col(i), c);
      lo = lo.cwiseMin(cloud.points_base.col(i));
      hi = hi.cwiseMax(cloud.points_base.col(i));
    }
  }
  for (const auto& fit : result.fits) {
    const auto c = colourOf(fit.id);
    const auto corners = boxCorners(fit.box);
    const int base = static_cast<int>(vertices.size());
    for (const auto& p : corners) add(p, c);
    static constexpr int kQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                         {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : kQuads) {
      faces.push_back({base + q[0], base + q[1], base + q[2]});
      faces.push_back({base + q[0], base + q[2], base + q[3]});
    }
  }
  if (result.table && (hi - lo).minCoeff() > -1e8) {
    // a patch of the table under everything seen, 10 cm beyond it
    const Eigen::Vector3d n = result.table->normal;
    const Eigen::Vector3d centre = (lo + hi) / 2;
    const Eigen::Vector3d on = centre - (n.dot(centre) - result.table->offset_m) * n;
    const Eigen::Vector3d e1 = n.unitOrthogonal();
    const Eigen::Vector3d e2 = n.cross(e1);
    const double half = (hi - lo).norm() / 2 + 0.1;
    const std::array<std::uint8_t, 3> grey{160, 160, 160};
    const int a = add(on - half * e1 - half * e2, grey);
    const int b = add(on + half * e1 - half * e2, grey);
    const int c = add(on + half * e1 + half * e2, grey);
    const int d = add(on - half * e1 + half * e2, grey);
    faces.push_back({a, b, c});
    faces.push_back({a, c, d});
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return {{path, 0, 0, "", "cannot write file"}};
    out << "ply\nformat binary_little_endian 1.0\ncomment tangent scene: fused clouds, boxes, table\n"
        << "element vertex " << vertices.size()
        << "\nproperty float x\nproperty float y\nproperty float z\n"
        << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        << "element face " << faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& v : vertices) {
      out.write(reinterpret_cast<const char*>(&v.x), 12);
      out.write(reinterpret_cast<const char*>(&v.r), 3);
    }
    for (const auto& f : faces) {
      const std::uint8_t three = 3;
      out.write(reinterpret_cast<const char*>(&three), 1);
      out.write(reinterpret_cast<const char*>(f.data()), 12);
    }
    if (!out) return {{path, 0, 0, "", "write failed"}};
  }
  std::filesystem::rename(tmp, path);
  return {};
}

}  // namespace

std::string summaryTable(const SceneResult& result) {
  std::map<std::uint32_t, const BoxFit*> fits;
  for (const auto& f : result.fits) fits[f.id] = &f;
  std::ostringstream out;
  out << std::left << std::setw(16) << "object" << std::right << std::setw(6) << "id" << std::setw(10) << "role"
      << std::setw(9) << "points" << std::setw(7) << "views" << std::setw(24) << "size (mm)" << std::setw(12)
      << "volume (l)" << std::setw(19) << "method" << std::setw(12) << "depth ok" << "  completion\n";
  char size[64], volume[32], completion[64], method[32], depth[32];
  for (const auto& c : result.clouds) {
    const auto it = fits.find(c.id);
    std::snprintf(method, sizeof method, "-");
    // of the mask pixels: with a valid depth / with a valid depth no other view contradicted
    std::snprintf(depth, sizeof depth, "%.0f/%.0f%%", 100 * c.shares.valid(),
                  100 * std::min(c.shares.valid(), c.shares.consistent()));
    if (it != fits.end()) {
      std::snprintf(method, sizeof method, "%s%s", constraints::toString(it->second->source.method),
                    it->second->source.conservative ? " (1 cam)" : "");
      const auto& s = it->second->box.size_m;
      std::snprintf(size, sizeof size, "%.0f x %.0f x %.0f", s.x() * 1e3, s.y() * 1e3, s.z() * 1e3);
      std::snprintf(volume, sizeof volume, "%.3f", it->second->box.volume() * 1e3);
      if (it->second->completed)
        std::snprintf(completion, sizeof completion, "down to table (gap %.0f mm%s)",
                      it->second->gap_to_table_m * 1e3, it->second->support_occluded ? ", support unseen" : "");
      else
        std::snprintf(completion, sizeof completion, "none");
    } else {
      std::snprintf(size, sizeof size, "-");
      std::snprintf(volume, sizeof volume, "-");
      std::snprintf(completion, sizeof completion, c.role == ObjectRole::kObstacle ? "skipped" : "no box (%s)",
                    toString(c.role));
    }
    out << std::left << std::setw(16) << c.name << std::right << std::setw(6) << c.id << std::setw(10)
        << toString(c.role) << std::setw(9) << c.points_base.cols() << std::setw(7) << c.cameras_seeing
        << std::setw(24) << size << std::setw(12) << volume << std::setw(19) << method << std::setw(12) << depth
        << "  " << completion << '\n';
  }
  // the points another camera contradicted, per object and camera pair (perception/README.md#views-must-agree)
  if (!result.rejections.empty()) {
    const auto camera = [&](std::size_t i) {
      return i < result.camera_names.size() ? result.camera_names[i] : std::to_string(i);
    };
    out << "points another camera contradicted (object: lifted in -> contradicted by: points)";
    std::uint32_t last = 0;
    for (const auto& r : result.rejections) {
      const auto name = std::find_if(result.clouds.begin(), result.clouds.end(),
                                     [&](const ObjectCloud& c) { return c.id == r.id; });
      if (r.id != last) out << "\n  " << (name != result.clouds.end() ? name->name : std::to_string(r.id)) << ":";
      else out << ",";
      last = r.id;
      out << " " << camera(r.from_camera) << " -> " << camera(r.by_camera) << ": " << r.points;
    }
    out << '\n';
  }
  if (result.table) {
    char plane[160];
    const auto& t = *result.table;
    std::snprintf(plane, sizeof plane, "table: normal [%.4f, %.4f, %.4f], offset %.4f m, %zu inliers\n",
                  t.normal.x(), t.normal.y(), t.normal.z(), t.offset_m, result.table_inliers);
    out << plane;
  }
  return out.str();
}

Result<ReportFiles> writeReport(const std::string& dir, const SceneDescription& scene,
                                const std::vector<View>& views, const SceneResult& result) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Diagnostics{{dir, 0, 0, "", "cannot create the report folder: " + ec.message()}};
  ReportFiles files;
  for (const auto& view : views) {
    const auto& camera = scene.cameras[view.camera_index].model;
    cv::Mat image = baseImage(view);
    drawMaskOutlines(&image, view.mask);
    for (const auto& fit : result.fits) drawBox(&image, camera, fit);
    const std::string path =
        (fs::path(dir) / ("overlay_" + safeName(camera.name) + "_" + safeName(view.frame) + ".png")).string();
    bool written = false;
    try {
      written = cv::imwrite(path, image);
    } catch (const cv::Exception& e) {
      return Diagnostics{{path, 0, 0, "", std::string("cannot write the overlay: ") + e.what()}};
    }
    if (!written) return Diagnostics{{path, 0, 0, "", "cannot write the overlay"}};
    files.overlays.push_back(path);
  }
  files.cloud_ply = (fs::path(dir) / "scene.ply").string();
  if (auto errors = writePly(files.cloud_ply, result); !errors.empty()) return errors;
  files.summary = (fs::path(dir) / "summary.txt").string();
  std::ofstream summary(files.summary, std::ios::trunc);
  summary << summaryTable(result);
  for (const auto& w : result.warnings) summary << "warning: " << w << '\n';
  if (!summary) return Diagnostics{{files.summary, 0, 0, "", "cannot write the summary"}};
  return files;
}

}  // namespace tangent::perception
