#include "tangent/calib/camera_io.hpp"

#include "detail/yaml_util.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace tangent::calib {

std::string FileError::str() const {
  std::string out = (file.empty() ? std::string("<input>") : file) + ":" + std::to_string(line) +
                    ":" + std::to_string(column) + ": ";
  if (!key.empty()) out += key + ": ";
  return out + message;
}

namespace {

// the reading helpers shared with the board and poses readers (detail/yaml_util.hpp)
using detail::fail;
using detail::Failure;
using detail::need;
using detail::number;
using detail::numbers;
using detail::positiveInt;

// {rows, cols, data} as written by OpenCV (with !!opencv-matrix) and by ROS
std::vector<double> matrixData(const YAML::Node& n, const std::string& key, int* rows, int* cols) {
  if (!n.IsMap()) fail(n, key, "expected a map with rows, cols, data");
  *rows = positiveInt(need(n, "rows"), key + ".rows");
  *cols = positiveInt(need(n, "cols"), key + ".cols");
  std::vector<double> data = numbers(need(n, "data"), key + ".data");
  if (data.size() != static_cast<std::size_t>(*rows) * static_cast<std::size_t>(*cols))
    fail(n["data"], key + ".data",
         "has " + std::to_string(data.size()) + " numbers, rows x cols = " +
             std::to_string(*rows * *cols));
  return data;
}

Eigen::Matrix3d matrixK(const std::vector<double>& v) {
  Eigen::Matrix3d K;
  K << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  return K;
}

// OpenCV orders coefficients k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4 [tx ty]]]]; we model the first
// five and accept longer vectors only when the extra terms are zero.
void setDistortion(CameraModel* cam, const std::vector<double>& d, const YAML::Node& at,
                   const std::string& key) {
  if (d.empty()) return;
  if (d.size() != 4 && d.size() != 5 && d.size() != 8 && d.size() != 12 && d.size() != 14)
    fail(at, key, "expected 4, 5, 8, 12 or 14 coefficients, got " + std::to_string(d.size()));
  for (std::size_t i = 5; i < d.size(); ++i)
    if (d[i] != 0)
      fail(at, key, "only plumb_bob (k1, k2, p1, p2, k3) is supported; coefficient " +
                        std::to_string(i) + " is non-zero");
  cam->distortion_model = DistortionModel::kPlumbBob;
  cam->distortion = {};
  for (std::size_t i = 0; i < std::min<std::size_t>(5, d.size()); ++i) cam->distortion[i] = d[i];
}

// cv::fisheye's k1, k2, k3, k4: exactly four
void setFisheye(CameraModel* cam, const std::vector<double>& d, const YAML::Node& at, const std::string& key) {
  if (d.size() != 4)
    fail(at, key, "the fisheye (equidistant) model has 4 coefficients k1, k2, k3, k4, got " + std::to_string(d.size()));
  cam->distortion_model = DistortionModel::kFisheye;
  cam->distortion = {d[0], d[1], d[2], d[3], 0.0};
}

bool isFisheyeName(const std::string& m) { return m == "fisheye" || m == "equidistant"; }

void checkCamera(const CameraModel& cam, const YAML::Node& root) {
  const std::string why = cam.check();
  if (!why.empty()) fail(root, "", why);
}

CameraModel readTangent(const YAML::Node& root) {
  const YAML::Node version = need(root, "version");
  if (number(version, "version") != 1) fail(version, "version", "unsupported version (reads 1)");
  CameraModel cam;
  if (root["name"].IsDefined() && root["name"].IsScalar()) cam.name = root["name"].Scalar();
  cam.width = positiveInt(need(root, "width"), "width");
  cam.height = positiveInt(need(root, "height"), "height");
  const YAML::Node k = need(root, "K");
  const auto kv = numbers(k, "K");
  if (kv.size() != 9) fail(k, "K", "expected 9 numbers (row-major 3x3), got " + std::to_string(kv.size()));
  cam.K = matrixK(kv);
  if (const YAML::Node d = root["distortion"]; d.IsDefined() && !d.IsNull()) {
    if (!d.IsMap()) fail(d, "distortion", "expected {model: plumb_bob|fisheye, coeffs: [...]}");
    const YAML::Node model = need(d, "model");
    const std::string m = model.IsScalar() ? model.Scalar() : "";
    if (m == "none") {
    } else if (m == "plumb_bob") {
      setDistortion(&cam, numbers(need(d, "coeffs"), "distortion.coeffs"), d["coeffs"],
                    "distortion.coeffs");
    } else if (isFisheyeName(m)) {
      setFisheye(&cam, numbers(need(d, "coeffs"), "distortion.coeffs"), d["coeffs"], "distortion.coeffs");
    } else {
      fail(model, "distortion.model", "unknown model '" + m + "' (expected plumb_bob, fisheye or none)");
    }
  }
  if (const YAML::Node t = root["T_base_camera"]; t.IsDefined()) {
    if (!t.IsSequence() || t.size() != 4) fail(t, "T_base_camera", "expected 4 rows of 4 numbers");
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r) {
      const auto row = numbers(t[r], "T_base_camera[" + std::to_string(r) + "]");
      if (row.size() != 4) fail(t[r], "T_base_camera", "expected 4 rows of 4 numbers");
      for (int c = 0; c < 4; ++c) T(r, c) = row[c];
    }
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
        std::abs(R.determinant() - 1) > 1e-6)
      fail(t, "T_base_camera", "rotation block is not a rotation (orthonormal, det +1)");
    if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
      fail(t, "T_base_camera", "last row must be [0, 0, 0, 1]");
    cam.T_base_camera.matrix() = T;
  }
  checkCamera(cam, root);
  return cam;
}

CameraModel readOpenCvOrRos(const YAML::Node& root, bool ros) {
  CameraModel cam;
  cam.width = positiveInt(need(root, "image_width"), "image_width");
  cam.height = positiveInt(need(root, "image_height"), "image_height");
  if (ros && root["camera_name"].IsDefined() && root["camera_name"].IsScalar())
    cam.name = root["camera_name"].Scalar();
  int rows = 0, cols = 0;
  const YAML::Node k = need(root, "camera_matrix");
  const auto kv = matrixData(k, "camera_matrix", &rows, &cols);
  if (rows != 3 || cols != 3) fail(k, "camera_matrix", "must be 3x3");
  cam.K = matrixK(kv);
  // ROS names the model; OpenCV's calibration sample writes fisheye_model: 1 beside a 4x1 vector
  bool fisheye = false;
  if (ros) {
    const YAML::Node model = root["distortion_model"];
    const std::string m = model.IsDefined() && model.IsScalar() ? model.Scalar() : "plumb_bob";
    fisheye = isFisheyeName(m);
    if (!fisheye && m != "plumb_bob" && m != "rational_polynomial")
      fail(model, "distortion_model",
           "unsupported distortion model '" + m +
               "' (plumb_bob, rational_polynomial with zero extra terms, or equidistant)");
  } else if (const YAML::Node f = root["fisheye_model"]; f.IsDefined()) {
    fisheye = number(f, "fisheye_model") != 0;
  }
  if (const YAML::Node d = root["distortion_coefficients"]; d.IsDefined()) {
    const std::vector<double> coeffs = matrixData(d, "distortion_coefficients", &rows, &cols);
    if (fisheye)
      setFisheye(&cam, coeffs, d, "distortion_coefficients");
    else
      setDistortion(&cam, coeffs, d, "distortion_coefficients");
  }
  checkCamera(cam, root);
  return cam;
}

std::string num(double v) {
  std::array<char, 64> buf{};
  auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v == 0 ? 0.0 : v);
  return std::string(buf.data(), ec == std::errc() ? ptr : buf.data());
}

// names are user text: let yaml-cpp quote and escape them
std::string quoted(const std::string& text) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << text;
  return e.c_str();
}

std::string list(const double* v, std::size_t n) {
  std::string out = "[";
  for (std::size_t i = 0; i < n; ++i) out += (i ? ", " : "") + num(v[i]);
  return out + "]";
}

}  // namespace

CameraResult parseIntrinsics(const std::string& text_in, const std::string& filename) {
  std::string text = text_in;
  // OpenCV writes "%YAML:1.0", which is not valid YAML 1.x; blank it out but keep line numbers.
  if (text.rfind("%YAML:", 0) == 0) text[0] = '#';
  try {
    if (text.find('\0') != std::string::npos) return FileError{filename, 0, 0, "", "binary data, not YAML"};
    int depth = 0;
    for (char c : text) {
      if (c == '[' || c == '{') {
        if (++depth > 64) return FileError{filename, 0, 0, "", "nesting deeper than 64 levels"};
      } else if ((c == ']' || c == '}') && depth > 0) {
        --depth;
      }
    }
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return FileError{filename, 1, 1, "", "expected a map of camera parameters"};
    if (root["format"].IsDefined()) {
      const YAML::Node f = root["format"];
      if (!f.IsScalar() || f.Scalar() != "tangent/camera")
        fail(f, "format", "unknown format (expected 'tangent/camera')");
      return readTangent(root);
    }
    if (!root["camera_matrix"].IsDefined())
      fail(root, "camera_matrix",
           "missing required key (not a tangent/camera, OpenCV or ROS camera_info file)");
    const bool opencv = root["camera_matrix"].Tag() == "tag:yaml.org,2002:opencv-matrix" ||
                        root["camera_matrix"]["dt"].IsDefined();
    return readOpenCvOrRos(root, !opencv);
  } catch (const Failure& f) {
    const bool known = f.mark.line >= 0;
    return FileError{filename, known ? f.mark.line + 1 : 0, known ? f.mark.column + 1 : 0, f.key,
                     f.message};
  } catch (const YAML::Exception& e) {
    const bool known = e.mark.line >= 0;
    return FileError{filename, known ? e.mark.line + 1 : 0, known ? e.mark.column + 1 : 0, "",
                     "YAML syntax error: " + e.msg};
  } catch (const std::exception& e) {
    return FileError{filename, 0, 0, "", std::string("cannot read: ") + e.what()};
  }
}

CameraResult readIntrinsics(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return FileError{path, 0, 0, "", std::string("cannot open file: ") + std::strerror(errno)};
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseIntrinsics(ss.str(), path);
}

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
      Eigen::Matrix<double, 4, 4, Eigen::RowMajor> T = cam.T_base_camera.matrix();
      out << "T_base_camera: [";
      for (int r = 0; r < 4; ++r) out << (r ? ", " : "") << list(T.data() + 4 * r, 4);
      out << "]\n";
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
