// tangent: one binary, git-style subcommands.
#include <CLI/CLI.hpp>

#include <iostream>

#include "validate.hpp"

#ifndef TANGENT_VERSION
#define TANGENT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"Tangent: a safety layer for robot foundation models (perception -> constraints -> ATACOM)",
               "tangent"};
  app.set_version_flag("--version", std::string("tangent ") + TANGENT_VERSION);
  app.require_subcommand(1);

  // validate
  std::vector<std::string> files;
  bool verbose = false;
  auto* validate = app.add_subcommand(
      "validate",
      "Check scene, constraint-set, sphere-cover, robot-config and camera files against the file "
      "formats. Prints `ok`, or one line per problem as FILE:LINE:COLUMN: key.path: what is wrong. "
      "Exit 0 only when every file is valid.");
  validate->add_option("FILE", files, "files to check (a scene folder means its scene.yaml)")
      ->required();
  validate->add_flag("-v,--verbose", verbose, "also print the detected format of each valid file");
  validate->callback([&] {
    bool all_ok = true;
    for (const auto& f : files) {
      std::string kind;
      const auto problems = tangent::tools::validateFile(f, &kind);
      for (const auto& p : problems) std::cout << p.str() << '\n';
      if (!problems.empty()) all_ok = false;
      if (problems.empty() && verbose) std::cout << f << ": " << kind << '\n';
    }
    if (all_ok) std::cout << "ok\n";
    throw CLI::RuntimeError(all_ok ? 0 : 1);
  });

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
