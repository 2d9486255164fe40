// A robot-side process using the installed filter: load the robot, the scene's constraints and the
// filter preset, then run control steps with a policy that drives the end effector down into the
// table. Prints the number of steps and the largest constraint value seen (<= 0: never violated).
#include <tangent/constraints.hpp>

// the umbrella header must not drag in yaml-cpp or OpenCV: a control process includes it as is
#if defined(YAML_H_62B23520_7C8E_11DE_8A39_0800200C9A66) || defined(CV_VERSION)
#error "tangent/constraints.hpp includes yaml-cpp or OpenCV"
#endif

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  using namespace tangent::constraints;
  if (argc != 4) {
    std::cerr << "usage: robot_process ROBOT_CONFIG CONSTRAINTS FILTER_CONFIG\n";
    return 2;
  }
  auto fail = [](const std::string& why) {
    std::cerr << why << '\n';
    return 1;
  };
  const auto config = readRobotConfig(argv[1]);
  if (!config) return fail(config.message());
  const auto model = RobotModel::load(*config);
  if (!model) return fail(model.message());
  const auto cover = readSphereCover(config->resolve(config->spheres));
  if (!cover) return fail(cover.message());
  const auto scene = readConstraintSet(argv[2]);
  if (!scene) return fail(scene.message());
  const auto file = readFilterFile(argv[3]);
  if (!file) return fail(file.message());
  auto options = rowOptions(*file, *model, *cover);
  if (!options) return fail(options.message());
  auto rows = RowSet::build(*model, *cover, *scene, *options);
  if (!rows) return fail(rows.message());
  auto filter = AtacomFilter::create(std::move(rows).value(), makeConfig(*file, *model));
  if (!filter) return fail(filter.message());

  const int n = model->dof();
  Eigen::VectorXd q(n), dq_policy(n), dq_safe(n);
  for (int j = 0; j < n; ++j) {
    const auto& l = model->limits()[static_cast<std::size_t>(j)];
    q[j] = (l.lower + l.upper) / 2;
  }
  dq_policy.setConstant(0.8);  // a policy that only pushes
  const double dt = filter->config().dt_s;
  double k_max = -1e9;
  int steps = 0;
  for (; steps < 2000; ++steps) {
    const FilterStep s = filter->step(q, dq_policy, dq_safe);
    k_max = std::max(k_max, s.k_max);
    q += dt * dq_safe;
  }
  std::printf("steps: %d k_max: %.6f\n", steps, k_max);
  return 0;
}
