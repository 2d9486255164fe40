// Kinematics::update and pointJacobian allocate nothing after construction: global operator new
// is replaced in this test binary and counted around 10,000 calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "../common/scenarios.hpp"
#include "tangent/constraints/kinematics.hpp"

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
    statuses += static_cast<int>(r.status);
    q += filter.config().dt_s * dq;
  }
  EXPECT_EQ(g_allocations.load() - before, 0) << "allocations in 10,000 filter steps (" << filter.rows() << " rows)";
  EXPECT_GT(statuses, 0);
}

}  // namespace
}  // namespace tangent::constraints
