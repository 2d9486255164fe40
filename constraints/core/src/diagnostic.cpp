#include "tangent/core/diagnostic.hpp"

namespace tangent {

std::string Diagnostic::str() const {
  // a problem that is not about a file (a solver that did not converge, say) has no location
  std::string out;
  if (!file.empty() || line > 0) {
    out = file.empty() ? std::string("<input>") : file;
    out += ':' + std::to_string(line) + ':' + std::to_string(column) + ": ";
  }
  if (!key.empty()) out += key + ": ";
  out += message;
  return out;
}

std::string joinDiagnostics(const Diagnostics& diagnostics) {
  std::string out;
  for (const auto& d : diagnostics) {
    if (!out.empty()) out += '\n';
    out += d.str();
  }
  return out;
}

}  // namespace tangent
