// constraints/README.md#the-cost-in-the-interior: what the filter costs in the interior, and recovery from violation.
#include <gtest/gtest.h>

#include <cstdio>

#include "../common/scenarios.hpp"
#include "tangent/constraints/filter_config.hpp"
#include "../common/seeded_random.hpp"

namespace tangent::constraints {
namespace {

using namespace tangent::testing;

struct Preset {
  const char* robot;
  const char* file;
};

class Semantics : public ::testing::TestWithParam<Preset> {};

// "Every row at least 10 cm (or 10% of its range) from its boundary": a joint row at 10% of its
// range from a limit has k = 0.8^2 - 1 = -0.36; a link-point row that is one side of a band
// needs 10% of the band; other rows 10 cm.
double interiorThreshold(const RowInfo& info, const RowSetOptions& options) {
  if (info.type == RowType::kJointLimit) return 0.36;
  if (info.type == RowType::kLinkPoint) {
    const LinkPointRow* me = nullptr;
    for (const auto& p : options.link_points)
      if (p.name == info.object) me = &p;
    for (const auto& p : options.link_points)
      if (me && p.link == me->link && p.axis == me->axis && p.upper != me->upper)
        return 0.1 * std::abs(p.bound_m - me->bound_m);
  }
  return 0.1;
}

// With every row at least 10 cm (or 10% of its range) inside, the safe action stays within 1% of
// the policy action; the measured deviation against the distance to the nearest boundary is
// printed as the table the note publishes.
TEST_P(Semantics, InteriorDeviationIsBelowOnePercent) {
  const Preset p = GetParam();
  Robot robot = loadBundled(p.robot);
  const auto file = readFilterFile(std::string(TANGENT_SOURCE_DIR) + "/data/filters/" + p.file).value();
  std::mt19937 rng(9);
  ConstraintSet scene;
  RowSetOptions options = file.rows;
  const bool pick = std::string(p.robot) == "fr3";
  if (pick) {
    scene = tableWithBoxes(rng, 2);
    if (options.scene_links.empty()) options.scene_links = *robot.config.scene_links;  // as setupFilter: the file's own first
  }
  auto rows = RowSet::build(robot.model, robot.cover, scene, options).value();
  AtacomFilter filter = AtacomFilter::create(rows, makeConfig(file, robot.model)).value();
  const int n = filter.dof(), m = filter.rows();
  // bins of the distance to the nearest boundary (-k_max, in m or normalised units)
  const double edges[] = {0.0, 0.01, 0.03, 0.1, 0.2, 1e9};
  double worst[5] = {0, 0, 0, 0, 0}, worst_interior = 0;
  int interior_samples = 0;
  int count[5] = {0, 0, 0, 0, 0};
  Eigen::VectorXd q, dq(n), k(m), psi(m);
  Eigen::MatrixXd J(m, n);
  for (int trial = 0; trial < 4000; ++trial) {
    if (!randomSafeStart(rows, robot.model, rng, 0.0, &q, 200)) continue;
    rows.evaluate(q, k, J, psi);
    const double distance = -k.maxCoeff();
    bool interior = true;
    for (int i = 0; i < m; ++i)
      interior &= -k[i] >= interiorThreshold(rows.info()[static_cast<std::size_t>(i)], options);
    const Eigen::VectorXd a = 0.2 * tangent::testing::uniformVector(rng, n).cwiseProduct(filter.config().v_max);
    filter.step(q, a, dq);
    const double deviation = (dq - a).norm() / a.norm();
    for (int b = 0; b < 5; ++b) {
      if (distance >= edges[b] && distance < edges[b + 1]) {
        worst[b] = std::max(worst[b], deviation);
        ++count[b];
      }
    }
    if (interior) {
      ++interior_samples;
      worst_interior = std::max(worst_interior, deviation);
      EXPECT_LT(deviation, 0.01) << "distance " << distance;
    }
  }
  std::printf("%s deviation |u_s - u_rfm| / |u_rfm| by distance to the nearest boundary:\n", p.file);
  for (int b = 0; b < 5; ++b)
    std::printf("  [%.2f, %.2f): %5d samples, worst %.2e\n", edges[b], std::min(edges[b + 1], 9.99), count[b], worst[b]);
  std::printf("  every row 10 cm / 10%% inside: %d samples, worst %.2e\n", interior_samples, worst_interior);
  EXPECT_GT(interior_samples, 50) << "too few interior samples to say anything";
}

// Starting in violation (a sphere inside a box, a joint beyond its limit), error correction
// brings the state back and the largest violation never grows.
TEST_P(Semantics, RecoversFromViolationWithoutGettingWorse) {
  const Preset p = GetParam();
  Robot robot = loadBundled(p.robot);
  const auto file = readFilterFile(std::string(TANGENT_SOURCE_DIR) + "/data/filters/" + p.file).value();
  RowSetOptions options = file.rows;
  ConstraintSet scene;
  Eigen::VectorXd q0(robot.model.dof());
  const bool pick = std::string(p.robot) == "fr3";
  if (pick) {
    if (options.scene_links.empty()) options.scene_links = *robot.config.scene_links;  // as setupFilter: the file's own first
    q0 << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
    Kinematics kin(robot.model);
    kin.update(q0);
    Box box;  // a box around the hand
    box.name = "around_hand";
    box.center_m = kin.T_base_link(robot.model.linkIndex("fr3_hand")).translation();
    box.size_m = Eigen::Vector3d(0.1, 0.1, 0.1);
    scene.boxes.push_back(box);
    // and one joint beyond its (margin-reduced) limit
    q0[0] = robot.model.limits()[0].upper - 0.01;
  } else {
    // a safe air hockey pose with the shoulder tipped forward: the mallet dips below the table
    q0 << 0.3291, 1.416, 0.5264, -0.5442, -0.7982, 0.6595, -0.2795;
    q0[1] += 0.25;
  }
  auto rows = RowSet::build(robot.model, robot.cover, scene, options).value();
  AtacomFilter filter = AtacomFilter::create(rows, makeConfig(file, robot.model)).value();
  const int n = filter.dof(), m = filter.rows();
  Eigen::VectorXd q = q0, dq(n), k(m), psi(m);
  Eigen::MatrixXd J(m, n);
  rows.evaluate(q, k, J, psi);
  const double start = k.maxCoeff();
  ASSERT_GT(start, 0) << "the start must be in violation";
  double previous = start;
  int steps = 0;
  const Eigen::VectorXd push = filter.config().v_max * 0.5;  // the policy keeps pushing
  for (; steps < 2000 && previous > 0; ++steps) {
    filter.step(q, push, dq);
    q += filter.config().dt_s * dq;
    rows.evaluate(q, k, J, psi);
    EXPECT_LE(k.maxCoeff(), previous + 1e-9) << "step " << steps;
    previous = k.maxCoeff();
  }
  Eigen::Index worst_row = 0;
  k.maxCoeff(&worst_row);
  std::printf("%s: from k_max = %.3g to %.3g (row %s %s) in %d steps (%.2f s)\n", p.file, start, previous,
              toString(rows.info()[static_cast<std::size_t>(worst_row)].type), rows.info()[static_cast<std::size_t>(worst_row)].object.c_str(),
              steps, steps * filter.config().dt_s);
  EXPECT_LE(previous, 0);
}

INSTANTIATE_TEST_SUITE_P(Presets, Semantics,
                         ::testing::Values(Preset{"fr3", "pick_fr3.yaml"}, Preset{"iiwa14", "air_hockey_iiwa14.yaml"}),
                         [](const ::testing::TestParamInfo<Preset>& p) { return std::string(p.param.robot); });

}  // namespace
}  // namespace tangent::constraints
