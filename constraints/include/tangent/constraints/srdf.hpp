#pragma once
// Self-collision pairs from a MoveIt SRDF (constraints/README.md#self-collision-pairs-from-an-srdf: "sphere pairs of non-adjacent links (pairs
// listed or derived from the SRDF's disabled pairs)"). Only <disable_collisions link1= link2=
// reason=> is read; every error names the SRDF file and line.

#include <string>
#include <utility>
#include <vector>

#include "tangent/core/diagnostic.hpp"
#include "tangent/constraints/robot_model.hpp"
#include "tangent/constraints/sphere_cover.hpp"

namespace tangent::constraints {

struct DisabledCollision {
  std::string link1, link2;
  std::string reason;  // "Adjacent", "Never", "Default", ... as written (may be empty)
  int line = 0;        // 1-based line of the element in the SRDF
};

struct Srdf {
  std::string path;
  std::string robot;  // <robot name=...>
  std::vector<DisabledCollision> disabled;
};

Result<Srdf> parseSrdf(const std::string& text, const std::string& filename);
Result<Srdf> readSrdf(const std::string& path);

// Every pair of links that carry spheres in `cover` and may collide: not disabled in the SRDF and
// not adjacent. Adjacent means at most one controlled joint lies on the tree path between the two
// links (fixed joints and joints held at configured values do not move them apart, so the FR3's
// link7, link8, hand and fingers are all adjacent to link6 and to each other). Pairs come in
// model link order (RobotModel::links()), each as (earlier, later). A disabled link that is not in
// the model is an error naming its SRDF line: a typo would silently enable a pair.
Result<std::vector<std::pair<std::string, std::string>>> selfCollisionPairs(const RobotModel& model,
                                                                            const SphereCover& cover,
                                                                            const Srdf& srdf);

}  // namespace tangent::constraints
