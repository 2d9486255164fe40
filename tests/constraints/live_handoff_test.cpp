// Live mode's hand-off on two threads, as in `tangent live --realtime`: a perception thread
// publishes constraint snapshots through a TripleBuffer while the control thread swaps each new
// one into the filter and steps. Every snapshot the filter takes must be whole (never half of two)
// and newer than the last. Its own binary, so that tools/tsan.sh can build it with
// ThreadSanitizer without the perception libraries.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "../common/scenarios.hpp"
#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/core/triple_buffer.hpp"

namespace tangent::constraints {
namespace {

using namespace tangent::testing;

TEST(LiveHandoff, TheControlThreadTakesWholeNewerSnapshotsWhilePerceptionPublishes) {
  Robot robot = loadBundled("fr3");
  ConstraintSet scene;
  scene.planes.push_back({"table", Eigen::Vector3d::UnitZ(), 0.0});
  RowSetOptions options;
  options.scene_links = *robot.config.scene_links;
  options.live_boxes = 4;
  AtacomFilter filter =
      AtacomFilter::create(RowSet::build(robot.model, robot.cover, scene, options).value(), pickPreset(robot.model)).value();
  TripleBuffer<ConstraintSnapshot> buffer{ConstraintSnapshot(4)};
  std::atomic<bool> done{false};
  std::atomic<long> control_steps{0};
  constexpr long kSnapshots = 3000;
  std::thread perception([&] {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    for (long s = 0; s < kSnapshots; ++s) {
      ConstraintSnapshot& slot = buffer.writeSlot();
      slot.sequence = s;
      slot.capture_time_s = 1e-3 * static_cast<double>(s);
      for (int b = 0; b < 4; ++b) {
        LiveBox& box = slot.boxes[static_cast<std::size_t>(b)];
        box.active = true;
        box.id = b;
        // every field carries the sequence, so that a torn copy shows
        box.center_m = Eigen::Vector3d(0.5 + 1e-5 * static_cast<double>(s), 0.2 * b - 0.3, 0.1);
        box.size_m = Eigen::Vector3d::Constant(0.05 + 1e-6 * static_cast<double>(s));
        box.velocity_mps = Eigen::Vector3d(1e-6 * static_cast<double>(s), 0, 0);
      }
      buffer.publish();
      // keep pace with the control thread (a step per 4 snapshots at least), so that the two
      // interleave whatever the scheduler does; a failed control loop must not leave this waiting
      while (control_steps.load() < s / 4 && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
    }
    done = true;
  });
  Eigen::VectorXd q(7), a = Eigen::VectorXd::Constant(7, 0.05), dq(7);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  long last = -1, taken = 0, steps = 0;
  while (!done.load() || buffer.fresh()) {
    if (buffer.fresh()) {
      const ConstraintSnapshot& s = buffer.latest();
      ASSERT_GT(s.sequence, last) << "newer than the last one taken";
      last = s.sequence;
      const double k = static_cast<double>(s.sequence);
      for (const LiveBox& box : s.boxes) {
        ASSERT_EQ(box.center_m.x(), 0.5 + 1e-5 * k);
        ASSERT_EQ(box.size_m.x(), 0.05 + 1e-6 * k);
        ASSERT_EQ(box.velocity_mps.x(), 1e-6 * k);
      }
      ASSERT_EQ(filter.setSnapshot(s), SnapshotProblem::kOk);
      ++taken;
    }
    const double now = filter.snapshotCaptureTime() + 0.01;
    const FilterStep r = filter.step(q, a, StepTimes{now, now, now}, dq);
    ASSERT_NE(r.status, FilterStatus::kInvalid);
    control_steps.store(++steps);
  }
  perception.join();
  EXPECT_EQ(last, kSnapshots - 1) << "the newest is always taken in the end";
  EXPECT_GT(taken, 1);
  EXPECT_GE(steps, taken) << "a step after every snapshot taken";
}

}  // namespace
}  // namespace tangent::constraints
