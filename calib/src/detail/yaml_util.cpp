#include "detail/yaml_util.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace tangent::calib::detail {

void fail(const YAML::Node& at, const std::string& key, const std::string& message) {
  throw Failure{at.IsDefined() ? at.Mark() : YAML::Mark::null_mark(), key, message};
}

YAML::Node need(const YAML::Node& map, const char* key) {
  YAML::Node n = map[key];
  if (!n.IsDefined()) fail(map, key, "missing required key");
  return n;
}

double number(const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) fail(n, key, "expected a number");
  std::string s = n.Scalar();
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  double v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size())
    fail(n, key, "expected a number, got '" + n.Scalar() + "'");
  if (!std::isfinite(v)) fail(n, key, "must be a finite number, got '" + n.Scalar() + "'");
  return v;
}

int positiveInt(const YAML::Node& n, const std::string& key) {
  const double v = number(n, key);
  if (v != std::floor(v) || v < 1 || v > 1e6) fail(n, key, "expected a positive integer");
  return static_cast<int>(v);
}

std::vector<double> numbers(const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence()) fail(n, key, "expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

std::string scalar(const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar() || n.Scalar().empty()) fail(n, key, "expected a non-empty string");
  return n.Scalar();
}

Eigen::Isometry3d transform(const YAML::Node& t, const std::string& key) {
  if (!t.IsSequence() || t.size() != 4) fail(t, key, "expected 4 rows of 4 numbers");
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    const auto row = numbers(t[r], key + "[" + std::to_string(r) + "]");
    if (row.size() != 4) fail(t[r], key, "expected 4 rows of 4 numbers");
    for (int c = 0; c < 4; ++c) T(r, c) = row[static_cast<std::size_t>(c)];
  }
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      std::abs(R.determinant() - 1) > 1e-6)
    fail(t, key, "rotation block is not a rotation (orthonormal, det +1)");
  if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) fail(t, key, "last row must be [0, 0, 0, 1]");
  Eigen::Isometry3d out;
  out.matrix() = T;
  return out;
}

void checkHeader(const YAML::Node& root, const std::string& expected) {
  const YAML::Node f = need(root, "format");
  if (!f.IsScalar() || f.Scalar() != expected) fail(f, "format", "unknown format (expected '" + expected + "')");
  const YAML::Node v = need(root, "version");
  if (number(v, "version") != 1) fail(v, "version", "unsupported version (reads 1)");
}

FileError toFileError(const std::string& filename, const Failure& f) {
  const bool known = f.mark.line >= 0;
  return FileError{filename, known ? f.mark.line + 1 : 0, known ? f.mark.column + 1 : 0, f.key, f.message};
}

FileError toFileError(const std::string& filename, const YAML::Exception& e) {
  const bool known = e.mark.line >= 0;
  return FileError{filename, known ? e.mark.line + 1 : 0, known ? e.mark.column + 1 : 0, "",
                   "YAML syntax error: " + e.msg};
}

std::string precheck(const std::string& text) {
  if (text.find('\0') != std::string::npos) return "binary data, not YAML";
  int depth = 0;
  for (char c : text) {
    if (c == '[' || c == '{') {
      if (++depth > 64) return "nesting deeper than 64 levels";
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return {};
}

std::string num(double v) {
  std::array<char, 64> buf{};
  auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v == 0 ? 0.0 : v);
  return std::string(buf.data(), ec == std::errc() ? ptr : buf.data());
}

std::string matrixText(const Eigen::Matrix4d& T) {
  std::string out = "[";
  for (int r = 0; r < 4; ++r) {
    out += r ? ", [" : "[";
    for (int c = 0; c < 4; ++c) out += (c ? ", " : "") + num(T(r, c));
    out += "]";
  }
  return out + "]";
}

std::variant<std::string, FileError> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return FileError{path, 0, 0, "", std::string("cannot open file: ") + std::strerror(errno)};
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace tangent::calib::detail
