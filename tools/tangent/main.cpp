// tangent: one binary, git-style subcommands. Every subcommand group lives in its own file
// (validate.cpp, robot_cmd.cpp, spheres_cmd.cpp, filter_cmd.cpp, scene_cmd.cpp, calib_cmd.cpp,
// render_cmd.cpp) and registers itself (cli_common.hpp); this file only parses.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <string>

#include "cli_common.hpp"

#ifndef TANGENT_VERSION
#define TANGENT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"Tangent: a safety layer for robot foundation models (perception -> constraints -> ATACOM)",
               "tangent"};
  app.set_version_flag("--version", std::string("tangent ") + TANGENT_VERSION);
  app.require_subcommand(1);
  tangent::tools::addRegisteredCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "tangent: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
