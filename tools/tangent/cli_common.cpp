#include "cli_common.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>

#include <unistd.h>

namespace tangent::tools {

void fail(const std::string& why) {
  std::cerr << "tangent: error: " << why << '\n';
  throw CLI::RuntimeError(1);
}

CLI::Validator finiteRange(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v)) return "'" + text + "' is not a finite number";
        if (v < lo || v > hi)
          return "'" + text + "' is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        return std::string();
      },
      "FINITE in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

bool stderrIsTty() { return isatty(STDERR_FILENO) != 0; }

Progress::Progress(int total) : total_(total), tty_(stderrIsTty()) {}

void Progress::step(int done, const std::string& what) const {
  // the trailing blanks wipe the rest of a longer previous line on a terminal
  std::cerr << (tty_ ? "\r" : "") << "[" << done + 1 << "/" << total_ << "] " << what << (tty_ ? "          " : "\n")
            << std::flush;
}

Progress::~Progress() {
  if (tty_) std::cerr << "\r" << std::string(70, ' ') << "\r" << std::flush;
}

namespace {
// function-local static: registration runs during static initialisation of other files
std::map<std::string, CommandAdder>& registry() {
  static std::map<std::string, CommandAdder> commands;
  return commands;
}
}  // namespace

bool registerCommand(const std::string& name, CommandAdder add) {
  return registry().emplace(name, std::move(add)).second;
}

void addRegisteredCommands(CLI::App& app) {
  for (auto& [name, add] : registry()) add(app);
}

}  // namespace tangent::tools
