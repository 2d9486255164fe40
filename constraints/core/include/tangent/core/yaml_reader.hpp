#pragma once
// Internal: a yaml-cpp cursor that turns every problem into a Diagnostic (file:line:column:key).
// Shared by the readers of constraints and perception; not part of the stable API.

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::detail {

// A node together with the key path that reached it ("boxes[2].size") and the node it came from,
// whose position is reported when this one is missing.
struct YamlNode {
  YAML::Node node;
  std::string path;
  YAML::Mark parent_mark;
  bool present() const { return node.IsDefined() && !node.IsNull(); }
};

// Read a whole file; a missing, unreadable or oversized file becomes a Diagnostic.
std::optional<std::string> readTextFile(const std::string& path, Diagnostics* errors);

// readX(path) for every parseX(text, filename): read the file, or return why it could not be.
template <class Parse>
auto parseFile(const std::string& path, Parse parse) -> decltype(parse(std::string(), path)) {
  Diagnostics errors;
  auto text = readTextFile(path, &errors);
  if (!text) return errors;
  return parse(*text, path);
}

class YamlReader {
 public:
  YamlReader(std::string file, Diagnostics* errors) : file_(std::move(file)), errors_(errors) {}

  const std::string& file() const { return file_; }
  std::size_t errorCount() const { return errors_->size(); }

  // Parse a document; syntax errors (and absurd nesting, which overflows yaml-cpp's recursive
  // parser) are reported, never thrown. The root must be a map.
  std::optional<YamlNode> parse(const std::string& text);

  // `format:` must equal `format`, `version:` be an integer in [1, max_version].
  bool header(const YamlNode& root, const char* format, int max_version);

  void error(const YamlNode& at, const std::string& message);
  void errorAt(const YAML::Mark& mark, const std::string& path, const std::string& message);

  // structure
  bool expectMap(const YamlNode& n);  // false unless a map; also reports duplicate keys
  bool expectSequence(const YamlNode& n);
  YamlNode required(const YamlNode& map, const char* key);  // reports a missing key
  YamlNode optional(const YamlNode& map, const char* key) const;
  std::vector<YamlNode> items(const YamlNode& sequence);  // checks it is a sequence

  // scalars: nullopt after reporting the problem
  std::optional<std::string> string(const YamlNode& n);  // non-empty
  std::optional<double> number(const YamlNode& n);       // finite
  std::optional<double> positive(const YamlNode& n);     // finite, > 0
  std::optional<double> nonNegative(const YamlNode& n);  // finite, >= 0
  std::optional<long long> integer(const YamlNode& n);
  std::optional<bool> boolean(const YamlNode& n);
  std::optional<std::vector<std::string>> strings(const YamlNode& n);

  // `count` numbers in a flat list (count 0: any length >= 1)
  std::optional<std::vector<double>> numbers(const YamlNode& n, std::size_t count);
  std::optional<Eigen::Vector3d> vector3(const YamlNode& n);
  // nested rows x cols list of finite numbers
  std::optional<Eigen::MatrixXd> matrix(const YamlNode& n, int rows, int cols);
  // 3x3 nested list, orthonormal with det +1 within kRotationTolerance
  std::optional<Eigen::Matrix3d> rotation(const YamlNode& n);
  // 4x4 nested list, last row [0 0 0 1], rotation block as above
  std::optional<Eigen::Isometry3d> transform(const YamlNode& n);

  // checks of already parsed values, reported at `at`
  bool checkRotation(const YamlNode& at, const Eigen::Matrix3d& R);

 private:
  std::string file_;
  Diagnostics* errors_;
};

// orthonormality and determinant tolerance of every rotation we read (constraints/README.md#common-rules)
inline constexpr double kRotationTolerance = 1e-6;

// child paths: "a" + "b" -> "a.b"; "a" + 3 -> "a[3]"
std::string childPath(const std::string& parent, const std::string& key);
std::string indexPath(const std::string& parent, std::size_t index);

}  // namespace tangent::detail
