#pragma once
// The bundled tabletop_3cam scene (three 1280x720 views, six obstacles), loaded and decoded once,
// outside every timed region: what scene_benchmark and live_benchmark time the pipeline on.
#include <string>
#include <vector>

#include "tangent/perception/images.hpp"
#include "tangent/perception/scene_description.hpp"

namespace tangent::bench {

struct Scene {
  perception::SceneDescription description;
  std::vector<perception::View> views;
};

inline const Scene& tabletop3cam() {
  static const Scene s = [] {
    const std::string dir = std::string(TANGENT_SOURCE_DIR) + "/data/scenes/tabletop_3cam";
    Scene loaded{perception::readSceneDescription(dir).value(), {}};
    loaded.views = perception::loadViews(loaded.description).value();
    return loaded;
  }();
  return s;
}

}  // namespace tangent::bench
