#pragma once
// Shared pieces of the `tangent` subcommands: one-line failures, finite-number validators, and a
// registry so that each subcommand group lives in its own file (scene_cmd.cpp, calib_cmd.cpp, ...)
// without main.cpp knowing them.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace tangent::tools {

// bad input on a subcommand: one line "tangent: error: WHY" on stderr, exit 1
[[noreturn]] void fail(const std::string& why);

// CLI::Range lets NaN through (every comparison with NaN is false): numbers must be finite first
CLI::Validator finiteRange(double lo, double hi);

// true when stderr is a terminal (progress bars redraw one line there, print lines otherwise)
bool stderrIsTty();

// Progress of a long command on stderr, "[3/12] what": one redrawn line on a terminal (cleared
// when done), a line per step in logs.
class Progress {
 public:
  explicit Progress(int total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void step(int done, const std::string& what) const;  // `done` steps finished, this one starting

 private:
  int total_;
  bool tty_;
};

// A subcommand group adds itself to the app. Use from a command file:
//   static const bool registered = tangent::tools::registerCommand("scene", addSceneCommand);
// Commands are added in name order so --help is stable.
using CommandAdder = std::function<void(CLI::App&)>;
bool registerCommand(const std::string& name, CommandAdder add);
void addRegisteredCommands(CLI::App& app);

}  // namespace tangent::tools
