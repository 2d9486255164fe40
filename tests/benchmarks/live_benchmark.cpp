// Live mode's figures (live/README.md#benchmarks), each beside its baseline in the same run:
// - FrameSetToSnapshot: one frame set of the bundled tabletop_3cam scene (three 1280x720 views,
//   six obstacles) through LivePerception::process into a snapshot, with the table known from the
//   first set as in `tangent live`; the baseline is the offline pipeline on the same views
//   (OfflinePipeline). Counters: the stages (ms, of the last iteration), worst_ms.
// - FilterStep/swaps:0 and /swaps:33: one filter step of pick_fr3 with six live boxes, without
//   and with a new snapshot swapped in every 33rd step (a 30 Hz camera at a 1 kHz control rate).
//   Counters: p50_us, p99_us, worst_us of the single steps.
// - SnapshotVisible: a perception thread publishes snapshots at 100 Hz through the TripleBuffer
//   while the control thread steps at 1 kHz (sleep_until); the time from publish() to the step
//   that uses the snapshot, p50/p99/worst (us). At 1 kHz it is at most a period plus a step.
// - RobotLinkRoundTrip: request -> filter step -> reply over UDP loopback, p50/p99/worst (us),
//   beside the in-process step (FilterStep/swaps:0).
// Run: bash tools/bench.sh, or
//   build-bench/tests/benchmarks/live_benchmark --benchmark_repetitions=20 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "../common/scenarios.hpp"
#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/constraints/filter_config.hpp"
#include "tangent/constraints/robot_link.hpp"
#include "tangent/core/triple_buffer.hpp"
#include "tangent/live/live_perception.hpp"
#include "tangent/perception/pipeline.hpp"
#include "tangent/perception/scene_description.hpp"

#include "bundled_scene.hpp"

namespace {

using namespace tangent;
using namespace tangent::testing;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
double usSince(Clock::time_point t0) { return std::chrono::duration<double, std::micro>(Clock::now() - t0).count(); }

// with repetitions, a "max" aggregate: its worst_ms is the slowest iteration of the whole run
double maxOf(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

// p50, p99 and worst of `samples` into the counters `<prefix>p50_us`, ...
void percentiles(benchmark::State& state, std::vector<double> samples, const std::string& prefix = "") {
  if (samples.empty()) return;
  std::sort(samples.begin(), samples.end());
  state.counters[prefix + "p50_us"] = samples[samples.size() / 2];
  state.counters[prefix + "p99_us"] = samples[samples.size() * 99 / 100];
  state.counters[prefix + "worst_us"] = samples.back();
}

using bench::Scene;
const Scene& scene() { return bench::tabletop3cam(); }

live::FrameSet frameSet(long long sequence, double stamp_s) {
  live::FrameSet f;
  f.sequence = sequence;
  for (const auto& v : scene().views) f.cameras.push_back({v, stamp_s, std::nullopt});
  return f;
}

void stageCounters(benchmark::State& state, const perception::StageTimes& t) {
  state.counters["lift_ms"] = t.lift_ms;
  state.counters["consistency_ms"] = t.consistency_ms;
  state.counters["plane_ms"] = t.plane_ms;
  state.counters["fuse_ms"] = t.fuse_ms;
  state.counters["clean_ms"] = t.clean_ms;
  state.counters["boxes_ms"] = t.boxes_ms;
  state.counters["silhouette_ms"] = t.silhouette_ms;
}

// the baseline: `tangent scene`'s pipeline on the same views (it searches the table every time,
// lifts through the camera models, and runs before LivePerception::create changed how freed
// memory is kept: registered first, it runs first)
void BM_OfflinePipeline(benchmark::State& state) {
  perception::PipelineOptions options;
  double worst_ms = 0;
  perception::StageTimes last;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    auto result = perception::runScenePipeline(scene().description, scene().views, options);
    worst_ms = std::max(worst_ms, msSince(t0));
    if (!result) {
      state.SkipWithError(result.message().c_str());
      return;
    }
    last = result->times;
    benchmark::ClobberMemory();
  }
  stageCounters(state, last);
  state.counters["worst_ms"] = worst_ms;
}
BENCHMARK(BM_OfflinePipeline)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("max", maxOf);

void BM_FrameSetToSnapshot(benchmark::State& state) {
  live::LiveOptions options;  // tangent live's defaults
  options.tracker.capacity = 16;
  live::LivePerception perception = live::LivePerception::create(scene().description, options).value();
  constraints::ConstraintSnapshot snapshot(16);
  // the first set finds the table, as in tangent live before its clock starts
  if (perception.process(frameSet(0, 0.0), &snapshot).kind != live::FrameOutcome::Kind::kPublished) {
    state.SkipWithError("the first frame set was not published");
    return;
  }
  long long sequence = 1;
  double worst_ms = 0;
  live::FrameOutcome last;
  for (auto _ : state) {
    state.PauseTiming();  // the frame set arrives decoded (the ingest thread's copy)
    live::FrameSet set = frameSet(sequence, static_cast<double>(sequence) / 30.0);
    ++sequence;
    state.ResumeTiming();
    const auto t0 = Clock::now();
    last = perception.process(std::move(set), &snapshot);
    worst_ms = std::max(worst_ms, msSince(t0));
    if (last.kind != live::FrameOutcome::Kind::kPublished) {
      state.SkipWithError(("frame set not published: " + last.error).c_str());
      return;
    }
    benchmark::ClobberMemory();
  }
  stageCounters(state, last.times);
  state.counters["tracker_and_rest_ms"] = last.total_ms - (last.times.lift_ms + last.times.consistency_ms +
                                                           last.times.plane_ms + last.times.fuse_ms +
                                                           last.times.clean_ms + last.times.boxes_ms);
  state.counters["worst_ms"] = worst_ms;
  int active = 0;
  for (const auto& b : snapshot.boxes) active += b.active;
  state.counters["boxes"] = active;
}
BENCHMARK(BM_FrameSetToSnapshot)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("max", maxOf);

// pick_fr3 (its filter file) with a table and six live box slots
struct LiveFilter {
  Robot robot = loadBundled("fr3");
  AtacomFilter filter = [this] {
    const auto file = readFilterFile(std::string(TANGENT_SOURCE_DIR) + "/data/filters/pick_fr3.yaml").value();
    ConstraintSet scene;
    scene.planes.push_back({"table", Eigen::Vector3d::UnitZ(), 0.0});
    RowSetOptions rows = file.rows;
    if (rows.scene_links.empty()) rows.scene_links = *robot.config.scene_links;  // the file's own first, as setupFilter
    rows.live_boxes = 6;
    return AtacomFilter::create(RowSet::build(robot.model, robot.cover, scene, rows).value(),
                                makeConfig(file, robot.model)).value();
  }();
  // six boxes around the arm's reach, moved a little with k (a new frame set)
  static void fill(ConstraintSnapshot* s, long long k, double capture_time_s) {
    s->sequence = k;
    s->capture_time_s = capture_time_s;
    for (std::size_t b = 0; b < s->boxes.size(); ++b) {
      LiveBox& box = s->boxes[b];
      box.active = true;
      box.id = static_cast<long long>(b);
      const double angle = 0.9 * static_cast<double>(b) - 2.2;
      box.center_m = Eigen::Vector3d(0.55 * std::cos(angle) + 1e-4 * static_cast<double>(k % 50),
                                     0.55 * std::sin(angle), 0.06);
      box.size_m = Eigen::Vector3d(0.08, 0.06, 0.12);
      box.velocity_mps = Eigen::Vector3d(0.01, 0, 0);
    }
  }
};

void BM_FilterStep(benchmark::State& state) {
  const long swap_every = state.range(0);
  LiveFilter p;
  ConstraintSnapshot snapshot(6);
  LiveFilter::fill(&snapshot, 0, 0.0);
  p.filter.setSnapshot(snapshot);
  Eigen::VectorXd q(7), a(7), dq(7);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.3, 0.3);
  std::vector<Eigen::VectorXd> actions(64, Eigen::VectorXd(7));
  for (auto& v : actions)
    for (int j = 0; j < 7; ++j) v[j] = noise(rng);
  std::vector<double> step_us;
  step_us.reserve(1 << 20);
  long i = 0;
  for (auto _ : state) {
    const double now = 1e-3 * static_cast<double>(i);
    const auto t0 = Clock::now();
    if (swap_every > 0 && i % swap_every == 0) {
      // a new frame set: the control thread copies the snapshot into its rows
      LiveFilter::fill(&snapshot, i / swap_every, now - 0.03);
      p.filter.setSnapshot(snapshot);
    }
    const FilterStep r = p.filter.step(q, actions[static_cast<std::size_t>(i) % actions.size()], StepTimes{now, now, now}, dq);
    if (step_us.size() < step_us.capacity()) step_us.push_back(usSince(t0));
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(dq.data());
    ++i;
  }
  percentiles(state, step_us);
  state.counters["rows"] = p.filter.rows();
}
BENCHMARK(BM_FilterStep)->ArgName("swaps")->Arg(0)->Arg(33)->ComputeStatistics("max", maxOf);

void BM_SnapshotVisible(benchmark::State& state) {
  for (auto _ : state) {
    LiveFilter p;
    TripleBuffer<ConstraintSnapshot> buffer{ConstraintSnapshot(6)};
    constexpr int kSnapshots = 100;  // 1 s at 100 Hz
    std::vector<Clock::time_point> published(kSnapshots);
    std::atomic<bool> done{false};
    const auto start = Clock::now();
    std::thread perception([&] {
      for (int k = 0; k < kSnapshots; ++k) {
        // off the 1 ms grid, so that publishes land anywhere in a control period
        std::this_thread::sleep_until(start + std::chrono::microseconds(10000 * k + 3700 * (k % 7) % 1000 + 500));
        LiveFilter::fill(&buffer.writeSlot(), k, 0.0);
        published[static_cast<std::size_t>(k)] = Clock::now();
        buffer.publish();
      }
      done = true;
    });
    Eigen::VectorXd q(7), a = Eigen::VectorXd::Constant(7, 0.05), dq(7);
    q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
    std::vector<double> visible_us;
    visible_us.reserve(kSnapshots);
    auto next = Clock::now();
    while (!done.load() || buffer.fresh()) {
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
      long long taken = -1;
      if (buffer.fresh()) {
        const ConstraintSnapshot& s = buffer.latest();
        p.filter.setSnapshot(s);
        taken = s.sequence;
      }
      p.filter.step(q, a, dq);
      // the step that used the snapshot has finished: it is visible to the robot now
      if (taken >= 0) visible_us.push_back(usSince(published[static_cast<std::size_t>(taken)]));
    }
    perception.join();
    percentiles(state, visible_us);
  }
}
BENCHMARK(BM_SnapshotVisible)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->ComputeStatistics("max", maxOf);

void BM_RobotLinkRoundTrip(benchmark::State& state) {
  LiveFilter p;
  ConstraintSnapshot snapshot(6);
  LiveFilter::fill(&snapshot, 0, 0.0);
  p.filter.setSnapshot(snapshot);
  auto server = RobotLinkServer::bind("udp://127.0.0.1:0", 7);
  if (!server) {
    state.SkipWithError(server.message().c_str());
    return;
  }
  std::atomic<bool> stop{false};
  std::thread thread([&] {
    while (!stop.load())
      server->serveOne(0.05, [&](const RobotRequest& request, RobotReply& reply) {
        const FilterStep r = p.filter.step(request.q, request.dq_policy,
                                           StepTimes{request.state_time_s, request.action_time_s, request.state_time_s},
                                           reply.dq_safe);
        reply.status = r.status;
        reply.k_max = r.k_max;
        reply.touching = r.touching_rows;
      });
  });
  auto client = RobotLinkClient::connect("udp://127.0.0.1:" + std::to_string(server->port()), 7);
  if (!client) {
    stop = true;
    thread.join();
    state.SkipWithError(client.message().c_str());
    return;
  }
  Eigen::VectorXd q(7), dq = Eigen::VectorXd::Constant(7, 0.1);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  RobotReply reply;
  reply.dq_safe.setZero(7);
  std::vector<double> round_trip_us;
  round_trip_us.reserve(1 << 20);
  long i = 0, lost = 0;
  for (auto _ : state) {
    const double t = 1e-3 * static_cast<double>(i++);
    const auto t0 = Clock::now();
    if (!client->call(q, dq, t, t, 1.0, &reply)) ++lost;
    if (round_trip_us.size() < round_trip_us.capacity()) round_trip_us.push_back(usSince(t0));
  }
  stop = true;
  thread.join();
  percentiles(state, round_trip_us);
  state.counters["lost"] = static_cast<double>(lost);
}
BENCHMARK(BM_RobotLinkRoundTrip)->UseRealTime()->ComputeStatistics("max", maxOf);

}  // namespace

BENCHMARK_MAIN();
