#include "tangent/calib/camera_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <optional>
#include <sstream>
#include <vector>

#include "detail/yaml_util.hpp"
#include "tangent/core/yaml_writer.hpp"

namespace tangent::calib {

namespace {

using detail::positiveInt;
using detail::YamlNode;
using detail::YamlReader;

// {rows, cols, data} as written by OpenCV (with !!opencv-matrix) and by ROS; nullopt after
// reporting the problem
std::optional<std::vector<double>> matrixData(YamlReader& r, const YamlNode& n, int* rows, int* cols) {
  if (!n.node.IsDefined()) return std::nullopt;  // missing: reported by required()
  if (!n.node.IsMap()) {
    r.error(n, "expected a map with rows, cols, data");
    return std::nullopt;
  }
  r.expectMap(n);  // duplicate keys
  const auto nr = positiveInt(r, r.required(n, "rows"));
  const auto nc = positiveInt(r, r.required(n, "cols"));
  const YamlNode data_node = r.required(n, "data");
  auto data = r.numbers(data_node, 0);
  if (!nr || !nc || !data) return std::nullopt;
  *rows = *nr;
  *cols = *nc;
  if (data->size() != static_cast<std::size_t>(*nr) * static_cast<std::size_t>(*nc)) {
    r.error(data_node, "has " + std::to_string(data->size()) + " numbers, rows x cols = " +
                           std::to_string(static_cast<long long>(*nr) * *nc));
    return std::nullopt;
  }
  return data;
}

Eigen::Matrix3d matrixK(const std::vector<double>& v) {
  Eigen::Matrix3d K;
  K << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  return K;
}

// OpenCV orders coefficients k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4 [tx ty]]]]; we model the first
// five and accept longer vectors only when the extra terms are zero.
void setDistortion(YamlReader& r, CameraModel* cam, const std::vector<double>& d, const YamlNode& at) {
  if (d.size() != 4 && d.size() != 5 && d.size() != 8 && d.size() != 12 && d.size() != 14) {
    r.error(at, "expected 4, 5, 8, 12 or 14 coefficients, got " + std::to_string(d.size()));
    return;
  }
  for (std::size_t i = 5; i < d.size(); ++i)
    if (d[i] != 0) {
      r.error(at, "only plumb_bob (k1, k2, p1, p2, k3) is supported; coefficient " + std::to_string(i) +
                      " is non-zero");
      return;
    }
  cam->distortion_model = DistortionModel::kPlumbBob;
  cam->distortion = {};
  for (std::size_t i = 0; i < std::min<std::size_t>(5, d.size()); ++i) cam->distortion[i] = d[i];
}

// cv::fisheye's k1, k2, k3, k4: exactly four
void setFisheye(YamlReader& r, CameraModel* cam, const std::vector<double>& d, const YamlNode& at) {
  if (d.size() != 4) {
    r.error(at, "the fisheye (equidistant) model has 4 coefficients k1, k2, k3, k4, got " + std::to_string(d.size()));
    return;
  }
  cam->distortion_model = DistortionModel::kFisheye;
  cam->distortion = {d[0], d[1], d[2], d[3], 0.0};
}

bool isFisheyeName(const std::string& m) { return m == "fisheye" || m == "equidistant"; }

// the whole camera, once every key has been read without a problem
void checkCamera(YamlReader& r, const CameraModel& cam, const YamlNode& root) {
  if (r.errorCount() != 0) return;
  if (const std::string why = cam.check(); !why.empty()) r.error(root, why);
}

// format: tangent/camera (the header has been checked)
CameraModel readTangent(YamlReader& r, const YamlNode& root) {
  CameraModel cam;
  if (const YamlNode name = r.optional(root, "name"); name.present())
    if (const auto v = r.string(name)) cam.name = *v;
  if (const auto v = positiveInt(r, r.required(root, "width"))) cam.width = *v;
  if (const auto v = positiveInt(r, r.required(root, "height"))) cam.height = *v;
  if (const auto k = r.numbers(r.required(root, "K"), 9)) cam.K = matrixK(*k);
  if (const YamlNode d = r.optional(root, "distortion"); d.present()) {
    if (!d.node.IsMap()) {
      r.error(d, "expected {model: plumb_bob|fisheye, coeffs: [...]}");
    } else {
      r.expectMap(d);  // duplicate keys
      const YamlNode model = r.required(d, "model");
      if (const auto m = r.string(model)) {
        if (*m == "none") {
        } else if (*m == "plumb_bob" || isFisheyeName(*m)) {
          const YamlNode coeffs = r.required(d, "coeffs");
          if (const auto c = r.numbers(coeffs, 0)) {
            if (*m == "plumb_bob")
              setDistortion(r, &cam, *c, coeffs);
            else
              setFisheye(r, &cam, *c, coeffs);
          }
        } else {
          r.error(model, "unknown model '" + *m + "' (expected plumb_bob, fisheye or none)");
        }
      }
    }
  }
  if (const YamlNode t = r.optional(root, "T_base_camera"); t.node.IsDefined())
    if (const auto T = r.transform(t)) cam.T_base_camera = *T;
  checkCamera(r, cam, root);
  return cam;
}

// OpenCV FileStorage (ros == false) or ROS camera_info (ros == true)
CameraModel readOpenCvOrRos(YamlReader& r, const YamlNode& root, bool ros) {
  CameraModel cam;
  if (const auto v = positiveInt(r, r.required(root, "image_width"))) cam.width = *v;
  if (const auto v = positiveInt(r, r.required(root, "image_height"))) cam.height = *v;
  // written by other tools: a name that is not a string is not worth refusing the file for
  if (const YamlNode name = r.optional(root, "camera_name"); ros && name.node.IsDefined() && name.node.IsScalar())
    cam.name = name.node.Scalar();
  int rows = 0, cols = 0;
  const YamlNode k = r.required(root, "camera_matrix");
  if (const auto kv = matrixData(r, k, &rows, &cols)) {
    if (rows != 3 || cols != 3)
      r.error(k, "must be 3x3");
    else
      cam.K = matrixK(*kv);
  }
  // ROS names the model; OpenCV's calibration sample writes fisheye_model: 1 beside a 4x1 vector
  bool fisheye = false;
  bool model_known = true;
  if (ros) {
    std::string m = "plumb_bob";
    if (const YamlNode model = r.optional(root, "distortion_model"); model.node.IsDefined()) {
      const auto v = r.string(model);
      model_known = v.has_value();
      if (v) m = *v;
      fisheye = isFisheyeName(m);
      if (v && !fisheye && m != "plumb_bob" && m != "rational_polynomial") {
        r.error(model, "unsupported distortion model '" + m +
                           "' (plumb_bob, rational_polynomial with zero extra terms, or equidistant)");
        model_known = false;
      }
    }
  } else if (const YamlNode f = r.optional(root, "fisheye_model"); f.node.IsDefined()) {
    const auto v = r.number(f);
    model_known = v.has_value();
    fisheye = v && *v != 0;
  }
  if (const YamlNode d = r.optional(root, "distortion_coefficients"); d.node.IsDefined()) {
    const auto coeffs = matrixData(r, d, &rows, &cols);
    if (coeffs && model_known) {
      if (fisheye)
        setFisheye(r, &cam, *coeffs, d);
      else
        setDistortion(r, &cam, *coeffs, d);
    }
  }
  checkCamera(r, cam, root);
  return cam;
}

// names are user text: let yaml-cpp quote and escape them
std::string quoted(const std::string& text) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << text;
  return e.c_str();
}

std::string list(const double* v, std::size_t n) { return tangent::detail::yamlList(std::vector<double>(v, v + n)); }

}  // namespace

Result<CameraModel> parseIntrinsics(const std::string& text_in, const std::string& filename) {
  std::string text = text_in;
  // OpenCV writes "%YAML:1.0", which is not valid YAML 1.x; blank it out but keep line numbers.
  if (text.rfind("%YAML:", 0) == 0) text[0] = '#';
  Diagnostics errors;
  YamlReader r(filename, &errors);
  const auto root = r.parse(text);
  if (!root) return errors;
  CameraModel cam;
  if (r.optional(*root, "format").node.IsDefined()) {  // ours: the one format/version check of the core
    r.header(*root, "tangent/camera", 1);
    cam = readTangent(r, *root);
  } else if (const YamlNode k = r.optional(*root, "camera_matrix"); !k.node.IsDefined()) {
    r.error(k, "missing required key (not a tangent/camera, OpenCV or ROS camera_info file)");
  } else {
    const bool opencv = k.node.Tag() == "tag:yaml.org,2002:opencv-matrix" ||
                        (k.node.IsMap() && k.node["dt"].IsDefined());
    cam = readOpenCvOrRos(r, *root, !opencv);
  }
  if (!errors.empty()) return errors;
  return cam;
}

Result<CameraModel> readIntrinsics(const std::string& path) { return tangent::detail::parseFile(path, parseIntrinsics); }

std::string writeIntrinsics(const CameraModel& cam, IntrinsicsFormat format) {
  std::ostringstream out;
  const double* K = nullptr;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> Kr = cam.K;
  K = Kr.data();
  const double* d = cam.distortion.data();
  const bool fisheye = cam.distortion_model == DistortionModel::kFisheye;
  // a pinhole camera is written with five zeros in OpenCV's and ROS's files, as their tools do
  const std::size_t n_coeffs = static_cast<std::size_t>(cam.coefficientCount());
  const std::size_t n_written = fisheye ? 4 : 5;
  switch (format) {
    case IntrinsicsFormat::kTangent: {
      out << "format: tangent/camera\nversion: 1\n";
      if (!cam.name.empty()) out << "name: " << quoted(cam.name) << "\n";
      out << "width: " << cam.width << "\nheight: " << cam.height << "\n";
      out << "K: " << list(K, 9) << "\n";
      out << "distortion: {model: " << toString(cam.distortion_model);
      if (n_coeffs > 0) out << ", coeffs: " << list(d, n_coeffs);
      out << "}\n";
      out << "T_base_camera: " << tangent::detail::yamlMatrix(cam.T_base_camera.matrix()) << "\n";
      break;
    }
    case IntrinsicsFormat::kOpenCv:
      out << "%YAML:1.0\n---\nimage_width: " << cam.width << "\nimage_height: " << cam.height
          << "\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: "
          << list(K, 9) << "\ndistortion_coefficients: !!opencv-matrix\n   rows: " << n_written
          << "\n   cols: 1\n   dt: d\n   data: " << list(d, n_written) << "\n";
      if (fisheye) out << "fisheye_model: 1\n";
      break;
    case IntrinsicsFormat::kRosCameraInfo: {
      const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      const double P[12] = {K[0], K[1], K[2], 0, K[3], K[4], K[5], 0, 0, 0, 1, 0};
      out << "image_width: " << cam.width << "\nimage_height: " << cam.height
          << "\ncamera_name: " << quoted(cam.name.empty() ? "camera" : cam.name)
          << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: " << list(K, 9)
          << "\ndistortion_model: " << (fisheye ? "equidistant" : "plumb_bob")
          << "\ndistortion_coefficients:\n  rows: 1\n  cols: " << n_written << "\n  data: "
          << list(d, n_written) << "\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: " << list(R, 9)
          << "\nprojection_matrix:\n  rows: 3\n  cols: 4\n  data: " << list(P, 12) << "\n";
      break;
    }
  }
  return out.str();
}

}  // namespace tangent::calib
