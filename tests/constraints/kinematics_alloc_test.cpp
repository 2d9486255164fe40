// Nothing on the control path allocates after construction: Kinematics,
// RowSet::evaluate, AtacomCore::solve, AtacomFilter::step, PolicyRunner and CartesianPolicy::map,
// each counted around 10,000 calls; and the hand-off of values between threads (TripleBuffer),
// on both sides.
//
// The counter sees every heap allocation, not only operator new: Eigen allocates with malloc, so
// this binary defines malloc, calloc, realloc, free and the aligned allocators itself, forwarding
// to glibc's __libc_* entry points (the executable's definitions interpose for every library,
// libstdc++'s operator new included). Under a sanitizer, which owns malloc, the sanitizer's own
// allocator hook counts instead, so the proofs still run there (tools/sanitize.sh). Counting is on
// only inside allocationsIn(), on the calling thread. AllocationCounter.* proves the hook works:
// it must see a deliberate Eigen temporary, or every zero below means nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "../common/scenarios.hpp"
#include "tangent/constraints/atacom.hpp"
#include "tangent/constraints/cartesian_policy.hpp"
#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/policy_runner.hpp"
#include "tangent/core/triple_buffer.hpp"

namespace {
std::atomic<long> g_total{0};    // every allocation since the start (the hook is alive)
std::atomic<long> g_counted{0};  // allocations while armed
thread_local bool t_armed = false;

inline void noteAllocation() {
  g_total.fetch_add(1, std::memory_order_relaxed);
  if (t_armed) g_counted.fetch_add(1, std::memory_order_relaxed);
}

// the heap allocations `body` makes on this thread
template <class F>
long allocationsIn(F&& body) {
  const long before = g_counted.load(std::memory_order_relaxed);
  t_armed = true;
  body();
  t_armed = false;
  return g_counted.load(std::memory_order_relaxed) - before;
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TANGENT_SANITIZER_OWNS_MALLOC 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define TANGENT_SANITIZER_OWNS_MALLOC 1
#endif
#endif

#ifdef TANGENT_SANITIZER_OWNS_MALLOC
// The sanitizer intercepts malloc (defining it here would hand its memory to glibc); its
// allocator calls this hook for every malloc, calloc, realloc, aligned allocation and new.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void onMalloc(const volatile void*, std::size_t) { noteAllocation(); }
void onFree(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree);
}  // namespace
#else
// glibc: the replacement set its manual asks for (malloc, free, calloc, realloc) plus the aligned
// allocators, all forwarding to glibc's own allocator, so memory from any of them may be freed
// by any other.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) noexcept {
  noteAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  noteAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  noteAllocation();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  noteAllocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  noteAllocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  noteAllocation();
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"
namespace {
const int g_hooks_installed = 1;
}  // namespace
#endif

namespace tangent::constraints {
namespace {

using namespace tangent::testing;

// escape hatches: what the loops compute is stored here, so nothing can be optimised away
void* volatile g_escape = nullptr;
volatile double g_sink = 0;

void report(const char* what, long allocations) {
  std::printf("%s: %ld allocations\n", what, allocations);
  ::testing::Test::RecordProperty(what, std::to_string(allocations));
}

TEST(AllocationCounter, SeesAnEigenTemporaryAndOperatorNew) {
  EXPECT_GT(g_hooks_installed, 0);
  EXPECT_GT(g_total.load(), 0) << "the hook must have seen the allocations of starting the test binary";
  const int n = static_cast<int>(std::random_device{}() % 5) + 8;  // a size the compiler cannot know
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(n, 0, 1), b = Eigen::VectorXd::Constant(n, 2);
  // a dynamic-size Eigen temporary: Eigen's aligned_malloc -> malloc, never operator new, so a
  // counter that only replaces operator new reports 0 here
  const long eigen = allocationsIn([&] {
    Eigen::VectorXd tmp = a + b;
    g_escape = tmp.data();
    g_sink = tmp.sum();
  });
  EXPECT_EQ(eigen, 1) << "Eigen::VectorXd tmp = a + b allocates once";
  // the standard library's operator new reaches malloc too
  const long vector = allocationsIn([&] {
    std::vector<double> v(static_cast<std::size_t>(n), 1.0);
    g_escape = v.data();
  });
  EXPECT_EQ(vector, 1) << "std::vector<double>(n)";
  // a lazy expression evaluated into a scalar allocates nothing, and the counter says so
  EXPECT_EQ(allocationsIn([&] { g_sink = (a + b).squaredNorm(); }), 0);
  // nothing is counted outside allocationsIn()
  const long before = g_counted.load();
  {
    Eigen::VectorXd outside = a + b;
    g_escape = outside.data();
  }
  EXPECT_EQ(g_counted.load(), before);
  report("deliberate Eigen temporary", eigen);
}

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
  const long during = allocationsIn([&] {
    for (int step = 0; step < 10000; ++step) {
      kin.update(qs[static_cast<std::size_t>(step % 100)]);
      for (int link = 0; link < links; ++link) {
        kin.pointJacobian(link, Eigen::Vector3d(0.01, 0.02, 0.03), J);
        checksum += J(0, 0) + kin.pointInBase(link, Eigen::Vector3d(0.01, 0, 0)).x();
      }
    }
  });
  report("Kinematics, 10,000 updates with every link's Jacobian", during);
  EXPECT_EQ(during, 0) << "allocations in 10,000 steps";
  EXPECT_TRUE(std::isfinite(checksum));
}

// Every row type evaluate() has: joint limits, workspace, planes, moving boxes, self-collision
// pairs and link points.
TEST(RowsAllocations, EvaluateAllocatesNothingForEveryRowType) {
  Robot robot = loadBundled("fr3");
  std::mt19937 rng(4);
  ConstraintSet scene = tableWithBoxes(rng, 3);
  scene.boxes[0].velocity_mps = Eigen::Vector3d(0.1, 0, 0);
  scene.boxes[0].angular_velocity_radps = Eigen::Vector3d(0, 0, 0.5);
  RowSetOptions options;
  options.scene_links = *robot.config.scene_links;
  options.self_collision_pairs = {{"fr3_link1", "fr3_link5"}, {"fr3_link2", "fr3_hand"}};
  options.link_points = {{"hand z_low", "fr3_hand", Eigen::Vector3d::Zero(), 2, 0.05, false},
                         {"hand x_high", "fr3_hand", Eigen::Vector3d(0, 0, 0.1), 0, 0.9, true}};
  RowSet rows = RowSet::build(robot.model, robot.cover, scene, options).value();
  const int n = rows.dof(), m = rows.rows();
  std::vector<bool> seen(6, false);
  for (const auto& info : rows.info()) seen[static_cast<std::size_t>(info.type)] = true;
  for (std::size_t t = 0; t < seen.size(); ++t) EXPECT_TRUE(seen[t]) << toString(static_cast<RowType>(t));
  Eigen::VectorXd k(m), psi(m), q(n);
  Eigen::MatrixXd J(m, n);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  double checksum = 0;
  const long during = allocationsIn([&] {
    for (int step = 0; step < 10000; ++step) {
      q[step % n] += step % 2 ? 1e-3 : -1e-3;
      rows.evaluate(q, k, J, psi);
      checksum += k[step % m] + J(step % m, step % n) + psi[0];
    }
  });
  report("RowSet::evaluate, 10,000 calls", during);
  EXPECT_EQ(during, 0) << "allocations in 10,000 evaluations of " << m << " rows";
  EXPECT_TRUE(std::isfinite(checksum));
}

// Both factorisation paths (eigensolver while |R|_F <= 1e3, SVD beyond) and both storage kinds
// (fixed-size for n = 7, the preallocated dynamic buffers otherwise).
TEST(AtacomCoreAllocations, SolveAllocatesNothingOnEveryPath) {
  for (int n : {7, 4}) {
    const int m = 24;
    std::mt19937 rng(static_cast<unsigned>(n));
    std::uniform_real_distribution<double> u(-1, 1);
    AtacomParams p;
    p.tau = 1e-6;
    p.slack_velocity = 10;
    struct Problem {
      Eigen::VectorXd k, psi, beta, u_rfm;
      Eigen::MatrixXd J;
    };
    std::vector<Problem> problems;
    for (int i = 0; i < 50; ++i) {
      Problem pr{Eigen::VectorXd(m), Eigen::VectorXd(m), Eigen::VectorXd::Constant(m, 5), Eigen::VectorXd(n),
                 Eigen::MatrixXd(m, n)};
      // half of them far from every boundary, half with more touching rows than joints
      for (int r = 0; r < m; ++r) pr.k[r] = (i % 2 && r < 2 * n) ? -p.tau * (1 - 0.5 * std::abs(u(rng))) : -0.3 - 0.2 * std::abs(u(rng));
      for (int r = 0; r < m; ++r) pr.psi[r] = u(rng);
      for (int j = 0; j < n; ++j) pr.u_rfm[j] = u(rng);
      for (int e = 0; e < pr.J.size(); ++e) pr.J.data()[e] = u(rng);
      problems.push_back(pr);
    }
    const Eigen::VectorXd v_max = Eigen::VectorXd::Constant(n, 1.5);
    AtacomCore core(n, m);
    Eigen::VectorXd ua(n), ut(n);
    int eig_path = 0, svd_path = 0;
    double checksum = 0;
    const long during = allocationsIn([&] {
      for (int step = 0; step < 10000; ++step) {
        const Problem& pr = problems[static_cast<std::size_t>(step) % problems.size()];
        core.solve(pr.k, pr.J, pr.psi, v_max, pr.beta, pr.u_rfm, p, ua, ut);
        // |R|_F^2 >= sigma_max^2 and <= n sigma_max^2: these two certainly took their path
        eig_path += n * core.sigmaMax() * core.sigmaMax() <= 1e6;
        svd_path += core.sigmaMax() > 1e3;
        checksum += ua[0] + ut[0] + std::min(core.touchingSigmaMin(), 1e3);  // +inf when none touches
      }
    });
    report(n == 7 ? "AtacomCore::solve, n = 7 (fixed size), 10,000 calls" : "AtacomCore::solve, n = 4 (dynamic), 10,000 calls",
           during);
    EXPECT_EQ(during, 0) << "n = " << n;
    EXPECT_GT(eig_path, 0) << n;
    EXPECT_GT(svd_path, 0) << n;
    EXPECT_TRUE(std::isfinite(checksum));
  }
}

TEST(FilterAllocations, TenThousandStepsAllocateNothing) {
  Robot robot = loadBundled("fr3");
  std::mt19937 rng(2);
  const ConstraintSet scene = tableWithBoxes(rng, 4);
  RowSetOptions options;
  options.scene_links = *robot.config.scene_links;
  options.self_collision_pairs = {{"fr3_link1", "fr3_link5"}, {"fr3_link2", "fr3_hand"}};
  AtacomFilter filter =
      AtacomFilter::create(RowSet::build(robot.model, robot.cover, scene, options).value(), pickPreset(robot.model)).value();
  const int n = filter.dof();
  Eigen::VectorXd q(n), a(n), poisoned(n), dq(n), q_touching(n);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  q_touching << 0, -0.3, 0, robot.model.limits()[3].upper, robot.model.limits()[4].lower, 2.0, 0;
  a.setConstant(0.3);
  poisoned = a;
  poisoned[2] = std::nan("");  // the NaN input, prepared outside: `a * NaN` would be a temporary
  long statuses = 0, touching = 0;
  const double dt = filter.config().dt_s;
  const long during = allocationsIn([&] {
    for (int step = 0; step < 10000; ++step) {
      a[step % n] = -a[step % n];
      // fresh, stale, from the future, NaN, and rows on their limits: every branch of step()
      StepTimes times;
      times.now_s = times.action_time_s = times.state_time_s = step * dt;
      if (step % 500 >= 450) times.action_time_s = 0;                       // the action stopped coming
      if (step % 700 == 699) times.state_time_s = times.now_s + 1;          // a state from the future
      const bool on_limits = step % 300 == 7;
      const auto r = step % 1000 == 999 ? filter.step(q, poisoned, dq)
                                        : filter.step(on_limits ? q_touching : q, a, times, dq);
      statuses += static_cast<int>(r.status) + r.touching_rows.count;
      touching += r.touching;
      if (!on_limits) q += dt * dq;
    }
  });
  report("AtacomFilter::step, 10,000 steps", during);
  EXPECT_EQ(during, 0) << "allocations in 10,000 filter steps (" << filter.rows() << " rows)";
  EXPECT_GT(statuses, 0);
  EXPECT_GT(touching, 0);
}

// A 4-joint arm (the FR3 cut at link 4): the filter on the dynamic-size path of AtacomCore.
TEST(FilterAllocations, FourJointArmStepsAllocateNothing) {
  const auto model = RobotModel::loadUrdf(std::string(TANGENT_SOURCE_DIR) + "/data/robots/fr3/fr3.urdf", "base", "fr3_link4");
  ASSERT_TRUE(model.ok()) << model.message();
  ASSERT_EQ(model->dof(), 4);
  Robot fr3 = loadBundled("fr3");
  SphereCover cover = fr3.cover;
  cover.links.erase(std::remove_if(cover.links.begin(), cover.links.end(),
                                   [&](const LinkSpheres& l) { return model->linkIndex(l.link) < 0; }),
                    cover.links.end());
  ConstraintSet scene;
  scene.planes.push_back({"table", Eigen::Vector3d::UnitZ(), 0.0});
  scene.planes.push_back({"wall", -Eigen::Vector3d::UnitX(), -0.4});
  auto rows = RowSet::build(*model, cover, scene, RowSetOptions{});
  ASSERT_TRUE(rows.ok()) << rows.message();
  FilterConfig config;  // v_max and a_max empty: the URDF limits and the default deceleration
  config.atacom.tau = 1e-3;
  config.atacom.slack_velocity = 30;
  AtacomFilter filter = AtacomFilter::create(std::move(rows).value(), config).value();
  Eigen::VectorXd q(4), a(4), dq(4);
  q << 0, 0.3, 0, -1.5;
  a << 0.4, 0.6, -0.3, 0.5;
  long touching = 0;
  const double dt = filter.config().dt_s;
  const long during = allocationsIn([&] {
    for (int step = 0; step < 10000; ++step) {
      if (step % 200 == 0) a = -a;
      StepTimes times;
      times.now_s = times.action_time_s = times.state_time_s = step * dt;
      if (step % 400 >= 350) times.action_time_s = 0;
      touching += filter.step(q, a, times, dq).touching;
      q += dt * dq;
    }
  });
  report("AtacomFilter::step, 4 joints (dynamic sizes), 10,000 steps", during);
  EXPECT_EQ(during, 0);
  EXPECT_TRUE(q.allFinite());
  EXPECT_GT(touching, 0) << "the wall and the table must have been touched";
}

TEST(RunnerAllocations, TenThousandRunnerStepsAllocateNothing) {
  // joint chunks at 15 Hz into a 60 Hz filter, with linear interpolation, chunk replacement,
  // stale gaps and a poisoned chunk: every branch of submit() and step()
  Robot robot = loadBundled("fr3");
  std::mt19937 rng(5);
  const ConstraintSet scene = tableWithBoxes(rng, 2);
  RowSetOptions options;
  options.scene_links = *robot.config.scene_links;
  AtacomFilter filter =
      AtacomFilter::create(RowSet::build(robot.model, robot.cover, scene, options).value(), pickPreset(robot.model)).value();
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
  const long during = allocationsIn([&] {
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
  });
  report("PolicyRunner, 10,000 joint-chunk steps", during);
  EXPECT_EQ(during, 0) << "allocations in 10,000 runner steps";
  EXPECT_GT(statuses, 0);
  EXPECT_GT(submitted, 2000);
}

TEST(RunnerAllocations, CartesianRunnerStepsAllocateNothing) {
  Robot robot = loadBundled("iiwa14");
  const auto file = readFilterFile(std::string(TANGENT_SOURCE_DIR) + "/data/filters/air_hockey_iiwa14.yaml").value();
  AtacomFilter filter =
      AtacomFilter::create(RowSet::build(robot.model, robot.cover, ConstraintSet{}, file.rows).value(), makeConfig(file, robot.model))
          .value();
  CartesianPolicy cartesian(robot.model);
  PolicyRunner runner(filter, {12.5, 16, 16, Interpolation::kZeroOrderHold}, &cartesian);
  Eigen::MatrixXd chunk(2, 16);
  for (int i = 0; i < 16; ++i) chunk.col(i) << 0.3 * std::cos(0.4 * i), 0.3 * std::sin(0.4 * i);
  Eigen::VectorXd q(7), dq(7);
  q << 0.3291, 1.416, 0.5264, -0.5442, -0.7982, 0.6595, -0.2795;
  long invalid = 0;
  const long during = allocationsIn([&] {
    for (int step = 0; step < 10000; ++step) {
      const double t = step / 50.0;
      if (step % 4 == 0) runner.submit(t, chunk);
      invalid += runner.step(q, t, t, dq).filter.status == FilterStatus::kInvalid;
      q += dq / 50.0;
    }
  });
  report("PolicyRunner with CartesianPolicy, 10,000 steps", during);
  EXPECT_EQ(during, 0) << "allocations in 10,000 Cartesian runner steps";
  EXPECT_TRUE(q.allFinite());
  EXPECT_EQ(invalid, 0);
}

TEST(CartesianAllocations, MapAllocatesNothing) {
  Robot robot = loadBundled("iiwa14");
  CartesianPolicyConfig config;
  config.axes = {true, true, true};
  CartesianPolicy policy(robot.model, config);
  Eigen::VectorXd q(7), v(3), dq(7), bad_v(3);
  q << 0.3291, 1.416, 0.5264, -0.5442, -0.7982, 0.6595, -0.2795;
  v << 0.2, -0.1, 0.05;
  bad_v << 0.2, std::nan(""), 0;
  long mapped = 0;
  const long during = allocationsIn([&] {
    for (int step = 0; step < 10000; ++step) {
      q[step % 7] += step % 2 ? 1e-3 : -1e-3;
      mapped += policy.map(q, step % 100 == 99 ? bad_v : v, dq);
      g_sink = policy.jacobian()(0, step % 7);
    }
  });
  report("CartesianPolicy::map, 10,000 calls", during);
  EXPECT_EQ(during, 0);
  EXPECT_EQ(mapped, 9900);
}

// a value with storage of its own, as a constraint snapshot has: boxes and rows
struct Snapshot {
  double capture_time_s = 0;
  Eigen::VectorXd values;
  Eigen::MatrixXd rows;
};

TEST(TripleBufferAllocations, PublishingAndReadingAllocateNothing) {
  Snapshot initial;
  initial.values = Eigen::VectorXd::Zero(64);
  initial.rows = Eigen::MatrixXd::Zero(24, 7);
  tangent::TripleBuffer<Snapshot> buffer(initial);  // three copies: allocates, once
  const Eigen::VectorXd source = Eigen::VectorXd::LinSpaced(64, 0, 1);
  double seen = 0;
  const long producer = allocationsIn([&] {
    for (int i = 0; i < 10000; ++i) {
      Snapshot& slot = buffer.writeSlot();
      slot.capture_time_s = i;
      slot.values = source;  // the same size: copied into the slot's storage
      slot.rows.setConstant(i);
      buffer.publish();
    }
  });
  const long consumer = allocationsIn([&] {
    for (int i = 0; i < 10000; ++i) {
      const Snapshot& s = buffer.latest();
      seen += s.capture_time_s + s.values[3] + s.rows(2, 2);
      buffer.writeSlot().capture_time_s = i;  // interleaved, as on two threads
      buffer.publish();
    }
  });
  g_sink = seen;
  EXPECT_EQ(producer, 0);
  EXPECT_EQ(consumer, 0);
  // and the counter would have seen a slot that grows
  EXPECT_GT(allocationsIn([&] {
              buffer.writeSlot().values = Eigen::VectorXd::Zero(128);
              buffer.publish();
            }),
            0);
}

// Live mode's control path: read the newest snapshot from the triple buffer, hand it to the filter
// and step, through every age regime (trusted, inflated, stale, from the future), with slots
// switching on and off and a refused snapshot now and then.
TEST(LiveFilterAllocations, SnapshotHandOffAndStepsAllocateNothing) {
  Robot robot = loadBundled("fr3");
  ConstraintSet scene;
  scene.planes.push_back({"table", Eigen::Vector3d::UnitZ(), 0.0});
  RowSetOptions options;
  options.scene_links = *robot.config.scene_links;
  options.live_boxes = 6;
  AtacomFilter filter =
      AtacomFilter::create(RowSet::build(robot.model, robot.cover, scene, options).value(), pickPreset(robot.model)).value();
  tangent::TripleBuffer<ConstraintSnapshot> buffer{ConstraintSnapshot(6)};
  const int n = filter.dof();
  Eigen::VectorXd q(n), a(n), dq(n);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  a.setConstant(0.2);
  const double dt = filter.config().dt_s;
  long statuses = 0, refused = 0;
  const long during = allocationsIn([&] {
    for (int step = 0; step < 10000; ++step) {
      const double now = step * dt;
      if (step % 3 == 0) {  // the perception side: a new frame set every third step
        ConstraintSnapshot& slot = buffer.writeSlot();
        slot.sequence = step;
        slot.capture_time_s = step % 900 < 600 ? now - 0.02 : now - 0.2 * (step % 900 - 600) * dt;
        for (int b = 0; b < 6; ++b) {
          LiveBox& box = slot.boxes[static_cast<std::size_t>(b)];
          box.active = (step / 50 + b) % 3 != 0;
          box.id = b;
          box.center_m = Eigen::Vector3d(0.4 + 0.05 * b, 0.3 * std::sin(0.001 * step + b), 0.1);
          box.size_m = Eigen::Vector3d(0.1, 0.1, 0.2);
          box.velocity_mps = Eigen::Vector3d(0, 0.1, 0);
        }
        if (step % 999 == 0) slot.boxes[1].center_m.x() = std::nan("");  // refused, the old one ages
        buffer.publish();
      }
      if (buffer.fresh()) refused += filter.setSnapshot(buffer.latest()) != SnapshotProblem::kOk;
      StepTimes times{now, now, now};
      if (step % 700 == 699) times.now_s = filter.snapshotCaptureTime() - 0.01;  // a snapshot from the future
      const auto r = filter.step(q, a, times, dq);
      statuses += static_cast<int>(r.status) + r.stale_inputs;
      a[step % n] = -a[step % n];
      q += dt * dq;
    }
  });
  report("live: TripleBuffer::latest + AtacomFilter::setSnapshot + step, 10,000 steps", during);
  EXPECT_EQ(during, 0) << "allocations in 10,000 live steps (" << filter.rows() << " rows)";
  EXPECT_GT(statuses, 0);
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace tangent::constraints
