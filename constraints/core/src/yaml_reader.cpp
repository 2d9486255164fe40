#include "tangent/core/yaml_reader.hpp"

#include <Eigen/LU>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace tangent::detail {
namespace {

// yaml-cpp's parser recurses once per nesting level; deep input would overflow the stack.
constexpr int kMaxNesting = 64;
constexpr std::size_t kMaxIndentColumns = 1024;
constexpr std::size_t kMaxFileBytes = 64u << 20;

std::string shortText(const std::string& s) {
  if (s.size() <= 40) return s;
  return s.substr(0, 37) + "...";
}

std::string nodeKind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "'" + shortText(n.Scalar()) + "'";
    case YAML::NodeType::Null: return "nothing";
    default: return "an undefined value";
  }
}

// yaml-cpp recurses once per nesting level. Flow nesting is counted directly (ignoring quoted
// text and comments); block nesting of depth d needs at least d columns of indentation or
// indicators ("- ", "? ") before the content, so the column of a line's first content bounds it.
const char* tooDeep(const std::string& text, int* line) {
  int flow = 0;
  *line = 0;
  char quote = 0;
  bool comment = false, leading = true;
  std::size_t column = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      comment = false;
      leading = true;
      column = 0;
      ++*line;
      continue;
    }
    if (leading) {
      if (c == ' ' || c == '\t' || c == '-' || c == '?' || c == ':') {
        if (++column > kMaxIndentColumns) return "indentation deeper than 1024 columns";
      } else {
        leading = false;
      }
    }
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"') {
        ++i;
      } else if (c == quote) {
        quote = 0;
      }
      continue;
    }
    if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      comment = true;
    } else if (c == '[' || c == '{') {
      if (++flow > kMaxNesting) return "nesting deeper than 64 levels";
    } else if ((c == ']' || c == '}') && flow > 0) {
      --flow;
    }
  }
  return nullptr;
}

YAML::Mark markOf(const YAML::Node& n) {
  if (!n.IsDefined()) return YAML::Mark::null_mark();
  return n.Mark();
}

bool parseDouble(const std::string& text, double* out) {
  std::string s = text;
  // strip surrounding spaces and a leading '+', which from_chars does not take
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  s = s.substr(b);
  if (!s.empty() && s[0] == '+') s = s.substr(1);
  if (s.empty()) return false;
  // YAML's spellings of the non-finite values
  const std::string lower = [&] {
    std::string l = s;
    for (auto& ch : l) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return l;
  }();
  if (lower == ".nan") {
    *out = std::nan("");
    return true;
  }
  if (lower == ".inf" || lower == "-.inf") {
    *out = lower[0] == '-' ? -HUGE_VAL : HUGE_VAL;
    return true;
  }
  const char* first = s.data();
  const char* last = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(first, last, *out);
  if (ec == std::errc::result_out_of_range) {
    *out = HUGE_VAL;  // reported as non-finite
    return ptr == last;
  }
  return ec == std::errc() && ptr == last;
}

}  // namespace

std::string childPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string indexPath(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::optional<std::string> readTextFile(const std::string& path, Diagnostics* errors) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    errors->push_back({path, 0, 0, "", std::string("cannot open file: ") + std::strerror(errno)});
    return std::nullopt;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    errors->push_back({path, 0, 0, "", "read error"});
    return std::nullopt;
  }
  std::string text = ss.str();
  if (text.size() > kMaxFileBytes) {
    errors->push_back({path, 0, 0, "", "file larger than 64 MiB"});
    return std::nullopt;
  }
  return text;
}

void YamlReader::errorAt(const YAML::Mark& mark, const std::string& path,
                         const std::string& message) {
  const bool known = mark.line >= 0;
  errors_->push_back(
      {file_, known ? mark.line + 1 : 0, known ? mark.column + 1 : 0, path, message});
}

void YamlReader::error(const YamlNode& at, const std::string& message) {
  const YAML::Mark mark = at.node.IsDefined() ? markOf(at.node) : at.parent_mark;
  errorAt(mark, at.path, message);
}

std::optional<YamlNode> YamlReader::parse(const std::string& text) {
  if (text.find('\0') != std::string::npos) {
    errorAt(YAML::Mark::null_mark(), "", "binary data (NUL byte), not a YAML file");
    return std::nullopt;
  }
  int line = 0;
  if (const char* why = tooDeep(text, &line)) {
    YAML::Mark at;
    at.line = line;
    at.column = 0;
    errorAt(at, "", why);
    return std::nullopt;
  }
  std::optional<YAML::Node> loaded;
  try {
    loaded.emplace(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    errorAt(e.mark, "", "YAML syntax error: " + e.msg);
    return std::nullopt;
  } catch (const std::exception& e) {
    errorAt(YAML::Mark::null_mark(), "", std::string("YAML parser failed: ") + e.what());
    return std::nullopt;
  }
  const YAML::Node& root = *loaded;
  YAML::Mark top;
  top.line = 0;
  top.column = 0;
  YamlNode r{root, "", top};
  if (!root.IsDefined() || root.IsNull()) {
    errorAt(top, "", "empty document");
    return std::nullopt;
  }
  if (!root.IsMap()) {
    error(r, "the document must be a map, got " + nodeKind(root));
    return std::nullopt;
  }
  if (!expectMap(r)) return std::nullopt;
  return r;
}

bool YamlReader::header(const YamlNode& root, const char* format, int max_version) {
  bool ok = true;
  const YamlNode f = optional(root, "format");
  if (!f.present()) {
    error(f, std::string("missing required key (expected '") + format + "')");
    ok = false;
  } else if (!f.node.IsScalar() || f.node.Scalar() != format) {
    error(f, "unknown format " + nodeKind(f.node) + " (expected '" + format + "')");
    ok = false;
  }
  const YamlNode v = required(root, "version");
  if (v.present()) {
    if (auto version = integer(v)) {
      if (*version < 1 || *version > max_version) {
        error(v, "unsupported version " + std::to_string(*version) + " (this build reads " +
                     format + (max_version == 1 ? std::string(" version 1)")
                                                : " versions 1 to " + std::to_string(max_version) + ")"));
        ok = false;
      }
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  return ok;
}

bool YamlReader::expectMap(const YamlNode& n) {
  if (!n.node.IsDefined()) return false;  // missing: reported by required()
  if (!n.node.IsMap()) {
    error(n, "expected a map, got " + nodeKind(n.node));
    return false;
  }
  // yaml-cpp keeps the first of two equal keys silently; a duplicated key is almost always a
  // copy-paste mistake that would drop a value, so it is an error.
  std::set<std::string> seen;
  for (const auto& kv : n.node) {
    if (!kv.first.IsScalar()) {
      errorAt(markOf(kv.first), n.path, "keys must be plain strings");
    } else if (!seen.insert(kv.first.Scalar()).second) {
      errorAt(markOf(kv.first), childPath(n.path, kv.first.Scalar()), "duplicate key");
    }
  }
  return true;  // duplicates are reported, the map is still read
}

bool YamlReader::expectSequence(const YamlNode& n) {
  if (!n.node.IsDefined()) return false;  // missing: reported by required()
  if (!n.node.IsSequence()) {
    error(n, "expected a list, got " + nodeKind(n.node));
    return false;
  }
  return true;
}

YamlNode YamlReader::optional(const YamlNode& map, const char* key) const {
  // yaml-cpp's Node::operator= aliases and throws on missing keys, so nodes are only ever
  // constructed here, never assigned; const operator[] does not insert.
  const YAML::Node& m = map.node;
  if (!m.IsDefined() || !m.IsMap())
    return {YAML::Node(YAML::NodeType::Undefined), childPath(map.path, key), markOf(map.node)};
  return {m[key], childPath(map.path, key), markOf(map.node)};
}

YamlNode YamlReader::required(const YamlNode& map, const char* key) {
  YamlNode child = optional(map, key);
  // a present key without a value is reported by the typed reader that reads it
  if (!child.node.IsDefined()) error(child, "missing required key");
  return child;
}

std::vector<YamlNode> YamlReader::items(const YamlNode& sequence) {
  std::vector<YamlNode> out;
  if (!expectSequence(sequence)) return out;
  const YAML::Node& s = sequence.node;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    out.push_back({s[i], indexPath(sequence.path, i), markOf(s)});
  return out;
}

std::optional<std::string> YamlReader::string(const YamlNode& n) {
  if (!n.node.IsDefined()) return std::nullopt;  // missing: reported by required()
  if (!n.node.IsScalar()) {
    error(n, "expected a string, got " + nodeKind(n.node));
    return std::nullopt;
  }
  if (n.node.Scalar().empty()) {
    error(n, "must not be empty");
    return std::nullopt;
  }
  return n.node.Scalar();
}

std::optional<double> YamlReader::number(const YamlNode& n) {
  if (!n.node.IsDefined()) return std::nullopt;  // missing: reported by required()
  if (!n.node.IsScalar()) {
    error(n, "expected a number, got " + nodeKind(n.node));
    return std::nullopt;
  }
  double value = 0;
  if (!parseDouble(n.node.Scalar(), &value)) {
    error(n, "expected a number, got " + nodeKind(n.node));
    return std::nullopt;
  }
  if (!std::isfinite(value)) {
    error(n, "must be a finite number, got " + nodeKind(n.node));
    return std::nullopt;
  }
  return value;
}

std::optional<double> YamlReader::positive(const YamlNode& n) {
  auto v = number(n);
  if (v && !(*v > 0)) {
    error(n, "must be > 0, got " + n.node.Scalar());
    return std::nullopt;
  }
  return v;
}

std::optional<double> YamlReader::nonNegative(const YamlNode& n) {
  auto v = number(n);
  if (v && !(*v >= 0)) {
    error(n, "must be >= 0, got " + n.node.Scalar());
    return std::nullopt;
  }
  return v;
}

std::optional<long long> YamlReader::integer(const YamlNode& n) {
  if (!n.node.IsDefined()) return std::nullopt;  // missing: reported by required()
  if (!n.node.IsScalar()) {
    error(n, "expected an integer, got " + nodeKind(n.node));
    return std::nullopt;
  }
  std::string s = n.node.Scalar();
  if (!s.empty() && s[0] == '+') s = s.substr(1);
  long long value = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
    error(n, "expected an integer, got " + nodeKind(n.node));
    return std::nullopt;
  }
  return value;
}

std::optional<bool> YamlReader::boolean(const YamlNode& n) {
  if (!n.node.IsDefined()) return std::nullopt;  // missing: reported by required()
  if (n.node.IsScalar()) {
    const std::string& s = n.node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off") return false;
  }
  error(n, "expected true or false, got " + nodeKind(n.node));
  return std::nullopt;
}

std::optional<std::vector<std::string>> YamlReader::strings(const YamlNode& n) {
  if (!n.node.IsDefined()) return std::nullopt;  // missing: reported by required()
  if (!expectSequence(n)) return std::nullopt;
  std::vector<std::string> out;
  bool ok = true;
  for (const auto& item : items(n)) {
    if (auto s = string(item)) {
      out.push_back(*s);
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<std::vector<double>> YamlReader::numbers(const YamlNode& n, std::size_t count) {
  if (!n.node.IsDefined()) return std::nullopt;  // missing: reported by required()
  if (!n.node.IsSequence()) {
    error(n, (count ? "expected a list of " + std::to_string(count) + " numbers, got "
                    : std::string("expected a list of numbers, got ")) +
                 nodeKind(n.node));
    return std::nullopt;
  }
  if ((count && n.node.size() != count) || (!count && n.node.size() == 0)) {
    error(n, "expected " + (count ? std::to_string(count) : std::string("at least 1")) +
                 " numbers, got " + std::to_string(n.node.size()));
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (const auto& item : items(n)) {
    if (auto v = number(item)) {
      out.push_back(*v);
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<Eigen::Vector3d> YamlReader::vector3(const YamlNode& n) {
  auto v = numbers(n, 3);
  if (!v) return std::nullopt;
  return Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
}

std::optional<Eigen::MatrixXd> YamlReader::matrix(const YamlNode& n, int rows, int cols) {
  if (!n.node.IsDefined()) return std::nullopt;  // missing: reported by required()
  if (!n.node.IsSequence() || n.node.size() != static_cast<std::size_t>(rows)) {
    error(n, "expected " + std::to_string(rows) + " rows of " + std::to_string(cols) +
                 " numbers (a nested list), got " +
                 (n.node.IsSequence() ? std::to_string(n.node.size()) + " rows"
                                      : nodeKind(n.node)));
    return std::nullopt;
  }
  Eigen::MatrixXd m(rows, cols);
  bool ok = true;
  const auto row_nodes = items(n);
  for (int r = 0; r < rows; ++r) {
    auto row = numbers(row_nodes[r], static_cast<std::size_t>(cols));
    if (!row) {
      ok = false;
      continue;
    }
    for (int c = 0; c < cols; ++c) m(r, c) = (*row)[c];
  }
  if (!ok) return std::nullopt;
  return m;
}

bool YamlReader::checkRotation(const YamlNode& at, const Eigen::Matrix3d& R) {
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = R.determinant();
  char buf[160];
  if (orth > kRotationTolerance) {
    std::snprintf(buf, sizeof buf,
                  "not a rotation: max |R^T R - I| = %.3g (tolerance 1e-6)", orth);
    error(at, buf);
    return false;
  }
  if (std::abs(det - 1.0) > kRotationTolerance) {
    std::snprintf(buf, sizeof buf, "not a rotation: det = %.6g (must be +1)", det);
    error(at, buf);
    return false;
  }
  return true;
}

std::optional<Eigen::Matrix3d> YamlReader::rotation(const YamlNode& n) {
  auto m = matrix(n, 3, 3);
  if (!m) return std::nullopt;
  Eigen::Matrix3d R = *m;
  if (!checkRotation(n, R)) return std::nullopt;
  return R;
}

std::optional<Eigen::Isometry3d> YamlReader::transform(const YamlNode& n) {
  auto m = matrix(n, 4, 4);
  if (!m) return std::nullopt;
  const Eigen::Matrix4d T = *m;
  if (T(3, 0) != 0 || T(3, 1) != 0 || T(3, 2) != 0 || T(3, 3) != 1) {
    error(n, "last row must be [0, 0, 0, 1]");
    return std::nullopt;
  }
  if (!checkRotation(n, T.topLeftCorner<3, 3>())) return std::nullopt;
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = T.topLeftCorner<3, 3>();
  iso.translation() = T.topRightCorner<3, 1>();
  return iso;
}

}  // namespace tangent::detail
