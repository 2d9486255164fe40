#include "tangent/core/yaml_writer.hpp"

#include <array>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace tangent::detail {

std::string yamlNumber(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  if (value == 0) value = 0;  // no "-0"
  std::array<char, 64> buf{};
  // shortest representation that parses back to exactly the same double
  auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  std::string s(buf.data(), ec == std::errc() ? ptr : buf.data());
  return s;
}

namespace {
bool isPlainSafe(const std::string& s) {
  if (s.empty()) return false;
  static const char* const kReserved[] = {"true", "false", "True", "False", "TRUE", "FALSE",
                                          "yes",  "no",    "on",   "off",   "null", "Null",
                                          "NULL", "~",     "Yes",  "No",    "y",    "n"};
  for (const char* r : kReserved)
    if (s == r) return false;
  const char c0 = s[0];
  if (!(std::isalpha(static_cast<unsigned char>(c0)) || c0 == '_' || c0 == '/' || c0 == '.'))
    return false;
  for (char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
                    c == '.' || c == '/';
    if (!ok) return false;
  }
  // a plain ".5" or ".inf" would read back as a number
  double ignored;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), ignored);
  if (ec == std::errc() && ptr == s.data() + s.size()) return false;
  if (s == ".inf" || s == ".nan" || s == ".Inf" || s == ".NaN" || s == ".INF" || s == ".NAN")
    return false;
  return true;
}
}  // namespace

std::string yamlString(const std::string& value) {
  if (isPlainSafe(value)) return value;
  std::string out = "\"";
  for (unsigned char c : value) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          static const char* hex = "0123456789abcdef";
          out += "\\x";
          out += hex[c >> 4];
          out += hex[c & 15];
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string yamlList(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ", ";
    out += yamlNumber(values[i]);
  }
  return out + "]";
}

std::string yamlList(const std::vector<std::string>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ", ";
    out += yamlString(values[i]);
  }
  return out + "]";
}

std::string yamlVector(const Eigen::Vector3d& v) { return yamlList({v.x(), v.y(), v.z()}); }

std::string yamlMatrix(const Eigen::MatrixXd& m) {
  std::string out = "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    if (r) out += ", ";
    std::vector<double> row(static_cast<std::size_t>(m.cols()));
    for (Eigen::Index c = 0; c < m.cols(); ++c) row[static_cast<std::size_t>(c)] = m(r, c);
    out += yamlList(row);
  }
  return out + "]";
}

Diagnostics writeTextFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return {{path, 0, 0, "", std::string("cannot write file: ") + std::strerror(errno)}};
    out << text;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      return {{path, 0, 0, "", "write failed"}};
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return {{path, 0, 0, "", "cannot replace file: " + why}};
  }
  return {};
}

namespace {
// bytes, not characters: conservative for multi-byte UTF-8
constexpr std::size_t kMaxImplicitKeyBytes = 1000;
}  // namespace

void YamlOut::indent() {
  if (pending_item_) {
    out_ << std::string(static_cast<std::size_t>(2 * (depth_ - 1)), ' ') << "- ";
    pending_item_ = false;
  } else {
    out_ << std::string(static_cast<std::size_t>(2 * depth_), ' ');
  }
}

YamlOut& YamlOut::field(const std::string& key, const std::string& value) {
  indent();
  // YAML limits implicit keys to 1024 characters; a longer key (a user's joint or package name)
  // is written as an explicit "? key" entry, whose ':' sits at the key's own indentation.
  if (key.size() > kMaxImplicitKeyBytes) {
    out_ << "? " << key << '\n' << std::string(static_cast<std::size_t>(2 * depth_), ' ') << ": "
         << value << '\n';
  } else {
    out_ << key << ": " << value << '\n';
  }
  return *this;
}

YamlOut& YamlOut::open(const std::string& key) {
  indent();
  out_ << key << ":\n";
  ++depth_;
  return *this;
}

YamlOut& YamlOut::item() {
  ++depth_;
  pending_item_ = true;
  return *this;
}

YamlOut& YamlOut::close() {
  if (depth_ > 0) --depth_;
  pending_item_ = false;
  return *this;
}

YamlOut& YamlOut::element(const std::string& value) {
  out_ << std::string(static_cast<std::size_t>(2 * depth_), ' ') << "- " << value << '\n';
  return *this;
}

YamlOut& YamlOut::comment(const std::string& text) {
  indent();
  out_ << "# " << text << '\n';
  return *this;
}

}  // namespace tangent::detail
