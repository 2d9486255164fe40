#pragma once
// The real FR3 and iiwa14 descriptions in ../shared with the links the cover targets name.
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "paths.hpp"

namespace tangent::testing {

struct Target {
  const char* label;
  std::string urdf;
  std::map<std::string, std::string> packages;
  const char* tip;
  std::vector<std::string> links;
};

// readable test names in failures instead of gtest's byte dump
inline void PrintTo(const Target& t, std::ostream* os) { *os << t.label; }

inline std::vector<Target> targets() {
  return {{"fr3", shared("robots/fr3/resources/fr3/fr3.urdf"),
           {{"franka_description", shared("robots/fr3/resources/fr3")}}, "fr3_hand_tcp",
           {"fr3_link0", "fr3_link1", "fr3_link2", "fr3_link3", "fr3_link4", "fr3_link5", "fr3_link6", "fr3_link7", "fr3_hand"}},
          {"iiwa14", shared("robots/iiwa14/iiwa_description/urdf/iiwa14_mesh_collision.urdf"),
           {{"drake_models", shared("robots/iiwa14")}}, "iiwa_link_ee",
           {"iiwa_link_0", "iiwa_link_1", "iiwa_link_2", "iiwa_link_3", "iiwa_link_4", "iiwa_link_5", "iiwa_link_6", "iiwa_link_7"}}};
}

}  // namespace tangent::testing
