// tangent render SPEC -o DIR: the synthetic renderer (tools/render) as a subcommand.
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "tangent/render/render.hpp"

namespace tangent::tools {
namespace {

void addRenderCommand(CLI::App& app) {
  struct Options {
    std::string spec, out, layout = "palette";
    bool force = false;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "render",
      "Render a synthetic table scene (tangent/render YAML) into a scene folder: scene.yaml with the "
      "perturbed extrinsics, <camera>/depth|masks|rgb/<frame>.png, and ground_truth.yaml with the true "
      "poses and boxes. Deterministic: the same spec gives the same bytes.");
  cmd->add_option("SPEC", options->spec, "render spec (tangent/render YAML)")->required();
  cmd->add_option("-o,--output", options->out, "scene folder to write (must not exist, or be empty)")->required();
  cmd->add_option("--mask-layout", options->layout,
                  "palette: <frame>.png DAVIS palette ids; binary: <frame>/<id>.png; sam2: <id>/<frame>.png")
      ->check(CLI::IsMember({"palette", "binary", "sam2"}))
      ->capture_default_str();
  cmd->add_flag("--force", options->force, "replace DIR if it holds a previous render");
  cmd->callback([options] {
    auto spec = render::readRenderSpec(options->spec);
    if (!spec) fail(spec.errors().front().str());
    const render::MaskLayout layout = options->layout == "binary" ? render::MaskLayout::kBinary
                                      : options->layout == "sam2" ? render::MaskLayout::kSam2
                                                                  : render::MaskLayout::kPalette;
    const auto& s = *spec;
    std::cerr << "rendering " << s.cameras.size() << " camera(s) x " << s.frames.size() << " frame(s), "
              << s.objects.size() << " object(s)";
    if (s.moving()) std::cerr << ", " << s.motions.size() << " moving (pixel counts below: frame 0)";
    std::cerr << "\n";
    auto summary = render::renderScene(s, options->out, layout, options->force, [](const render::RenderProgress& p) {
      char line[256];
      std::snprintf(line, sizeof line, "[%zu/%zu] %s: %lld object pixels, %.2f s\n", p.camera_index + 1, p.camera_count,
                    p.camera.c_str(), p.object_pixels, p.seconds);
      std::cerr << line << std::flush;
    });
    if (!summary) fail(summary.errors().front().str());
    // visible pixels per object and camera: a glance shows an object nobody sees
    char line[256];
    std::printf("%-4s %-16s %-9s", "id", "object", "role");
    for (const auto& cam : s.cameras) std::printf(" %12s", cam.model.name.c_str());
    std::printf("\n");
    for (const auto& o : s.objects) {
      std::snprintf(line, sizeof line, "%-4lld %-16s %-9s", o.id, o.name.c_str(), perception::toString(o.role));
      std::printf("%s", line);
      for (const auto& view : summary->views) std::printf(" %12lld", view.visible_pixels.at(o.id));
      std::printf("\n");
    }
    std::printf("wrote %s (%zu files)\n", options->out.c_str(), summary->files.size());
    std::fflush(stdout);
  });
}

}  // namespace

static const bool registered = tangent::tools::registerCommand("render", addRenderCommand);

}  // namespace tangent::tools
