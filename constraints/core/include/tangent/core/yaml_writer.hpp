#pragma once
// Internal: a small emitter with a fixed key order and shortest round-trip number formatting, so
// written files are stable, diff-friendly and read back to the same doubles.

#include <Eigen/Core>

#include <sstream>
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::detail {

std::string yamlNumber(double value);  // shortest text that reads back to exactly `value`
std::string yamlString(const std::string& value);  // plain when safe, else double-quoted
std::string yamlList(const std::vector<double>& values);       // [a, b, c]
std::string yamlList(const std::vector<std::string>& values);  // [a, b]
std::string yamlVector(const Eigen::Vector3d& v);
std::string yamlMatrix(const Eigen::MatrixXd& m);  // [[...], [...]]

// Write through a temporary file in the same folder and rename, so readers never see half a file
// and a failure leaves any previous file untouched.
Diagnostics writeTextFileAtomic(const std::string& path, const std::string& text);

class YamlOut {
 public:
  // `key: value` at the current indentation
  YamlOut& field(const std::string& key, const std::string& value);
  // `key:` followed by a nested block
  YamlOut& open(const std::string& key);
  // `- ` starting a map inside a sequence; the next fields are indented under it
  YamlOut& item();
  YamlOut& close();
  // `- value` (a scalar or a flow collection) inside the current sequence
  YamlOut& element(const std::string& value);
  YamlOut& comment(const std::string& text);
  std::string str() const { return out_.str(); }

 private:
  void indent();
  std::ostringstream out_;
  int depth_ = 0;
  bool pending_item_ = false;
};

}  // namespace tangent::detail
