// Kinematics::update and pointJacobian allocate nothing after construction: global operator new
// is replaced in this test binary and counted around 10,000 calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "../common/scenarios.hpp"
#include "tangent/constraints/cartesian_policy.hpp"
#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/policy_runner.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// the replacements pair malloc with free on purpose; GCC cannot see that through operator new
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace tangent::constraints {
namespace {

TEST(KinematicsAllocations, UpdateAndJacobiansAllocateNothing) {
  const auto model = RobotModel::loadUrdf(std::string(TANGENT_SOURCE_DIR) +
                                              "/../shared/robots/fr3/resources/fr3/fr3.urdf",
                                          "base", "fr3_hand_tcp");
  ASSERT_TRUE(model.ok()) << model.message();
  Kinematics kin(*model);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, model->dof());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model->dof());
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::VectorXd> qs(100, q);
  for (auto& x : qs)
    for (int i = 0; i < x.size(); ++i) x[i] = u(rng);
  const int links = static_cast<int>(model->links().size());
  double checksum = 0;
  const long before = g_allocations.load();
  for (int step = 0; step < 10000; ++step) {
    kin.update(qs[static_cast<std::size_t>(step % 100)]);
    for (int link = 0; link < links; ++link) {
      kin.pointJacobian(link, Eigen::Vector3d(0.01, 0.02, 0.03), J);
      checksum += J(0, 0);
    }
  }
  EXPECT_GT(before, 0) << "the counter must have seen the allocations of loading the model";
  const long during = g_allocations.load() - before;
  EXPECT_EQ(during, 0) << "allocations in 10,000 steps";
  EXPECT_TRUE(std::isfinite(checksum));
}

TEST(FilterAllocations, TenThousandStepsAllocateNothing) {
  using namespace tangent::testing;
  Robot robot = loadBundled("fr3");
  std::mt19937 rng(2);
  const ConstraintSet scene = tableWithBoxes(rng, 4);
  RowSetOptions options;
  options.scene_links = *robot.config.scene_links;
  options.self_collision_pairs = {{"fr3_link1", "fr3_link5"}, {"fr3_link2", "fr3_hand"}};
  AtacomFilter filter(RowSet::build(robot.model, robot.cover, scene, options).value(), pickPreset(robot.model));
  const int n = filter.dof();
  Eigen::VectorXd q(n), a(n), dq(n);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  a.setConstant(0.3);
  long statuses = 0;
  const long before = g_allocations.load();
  for (int step = 0; step < 10000; ++step) {
    a[step % n] = -a[step % n];
    // fresh, then stale, then NaN inputs: every branch of step()
    const double t = step * filter.config().dt_s;
    const auto r = step % 1000 == 999 ? filter.step(q, a * std::nan(""), dq)
                                      : filter.step(q, a, t, step % 500 < 450 ? t : 0.0, t, dq);
    statuses += static_cast<int>(r.status) + r.touching_rows.count;
    q += filter.config().dt_s * dq;
  }
  EXPECT_EQ(g_allocations.load() - before, 0) << "allocations in 10,000 filter steps (" << filter.rows() << " rows)";
  EXPECT_GT(statuses, 0);
}

TEST(RunnerAllocations, TenThousandRunnerStepsAllocateNothing) {
  // joint chunks at 15 Hz into a 60 Hz filter, with linear interpolation, chunk replacement,
  // stale gaps and a poisoned chunk: every branch of submit() and step()
  using namespace tangent::testing;
  Robot robot = loadBundled("fr3");
  std::mt19937 rng(5);
  const ConstraintSet scene = tableWithBoxes(rng, 2);
  RowSetOptions options;
  options.scene_links = *robot.config.scene_links;
  AtacomFilter filter(RowSet::build(robot.model, robot.cover, scene, options).value(), pickPreset(robot.model));
  PolicyRunner runner(filter, {15, 10, 8, Interpolation::kLinear});
  const int n = filter.dof();
  Eigen::MatrixXd chunk(n, 10), poisoned(n, 10);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int i = 0; i < chunk.size(); ++i) chunk.data()[i] = u(rng);
  poisoned = chunk;
  poisoned(2, 0) = std::nan("");
  Eigen::VectorXd q(n), dq(n);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  long statuses = 0, submitted = 0;
  const double dt = filter.config().dt_s;
  const long before = g_allocations.load();
  for (int step = 0; step < 10000; ++step) {
    const double t = step * dt;
    // a chunk every 4 control steps, but none during every 10th stretch of 100 steps
    if (step % 4 == 0 && step % 1000 < 900) {
      chunk.row(step % n) *= -1;
      submitted += runner.submit(t, step % 2000 == 0 ? poisoned : chunk) == SubmitResult::kAccepted;
    }
    const RunnerStep r = runner.step(q, t, t, dq);
    statuses += static_cast<int>(r.filter.status) + r.action;
    q += dt * dq;
  }
  EXPECT_EQ(g_allocations.load() - before, 0) << "allocations in 10,000 runner steps";
  EXPECT_GT(statuses, 0);
  EXPECT_GT(submitted, 2000);
}

TEST(RunnerAllocations, CartesianRunnerStepsAllocateNothing) {
  using namespace tangent::testing;
  Robot robot = loadBundled("iiwa14");
  const auto file = readFilterFile(std::string(TANGENT_SOURCE_DIR) + "/data/filters/air_hockey_iiwa14.yaml").value();
  AtacomFilter filter(RowSet::build(robot.model, robot.cover, ConstraintSet{}, file.rows).value(), makeConfig(file, robot.model));
  CartesianPolicy cartesian(robot.model);
  PolicyRunner runner(filter, {12.5, 16, 16, Interpolation::kZeroOrderHold}, &cartesian);
  Eigen::MatrixXd chunk(2, 16);
  for (int i = 0; i < 16; ++i) chunk.col(i) << 0.3 * std::cos(0.4 * i), 0.3 * std::sin(0.4 * i);
  Eigen::VectorXd q(7), dq(7);
  q << 0.3291, 1.416, 0.5264, -0.5442, -0.7982, 0.6595, -0.2795;
  long invalid = 0;
  const long before = g_allocations.load();
  for (int step = 0; step < 10000; ++step) {
    const double t = step / 50.0;
    if (step % 4 == 0) runner.submit(t, chunk);
    invalid += runner.step(q, t, t, dq).filter.status == FilterStatus::kInvalid;
    q += dq / 50.0;
  }
  EXPECT_EQ(g_allocations.load() - before, 0) << "allocations in 10,000 Cartesian runner steps";
  EXPECT_TRUE(q.allFinite());
  EXPECT_EQ(invalid, 0);
}

}  // namespace
}  // namespace tangent::constraints
