// The scene pipeline end to end, from decoded images to the constraint set, on the bundled
// tabletop_3cam scene (three 1280x720 views, six obstacles), and the same pipeline written with
// Open3D 0.16 in the same run (when Open3D was found at configure time).
// Run: bash tools/bench.sh, or
//   build-bench/tests/benchmarks/scene_benchmark --benchmark_repetitions=20 --benchmark_report_aggregates_only=true
// Counters: worst_ms (slowest single iteration), <object>_cm3 (box volume; ours without the
// object's margin, so both are the fitted box), total_cm3. The summary at the end gives the
// medians and the ratio.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "tangent/perception/pipeline.hpp"
#include "tangent/perception/scene_description.hpp"

#include "bundled_scene.hpp"

#ifdef TANGENT_BENCH_OPEN3D
#include "open3d_pipeline.hpp"
#endif

namespace {

using namespace tangent;

using bench::Scene;
const Scene& scene() { return bench::tabletop3cam(); }

std::string objectName(std::uint32_t id) {
  const perception::SceneObject* o = scene().description.findObject(id);
  return o && !o->name.empty() ? o->name : "obj_" + std::to_string(id);
}

using Clock = std::chrono::steady_clock;

// with repetitions, a "max" aggregate: its worst_ms is the slowest iteration of the whole run
double maxOf(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

void BM_Tangent(benchmark::State& state) {
  const Scene& s = scene();
  perception::PipelineOptions options;  // the CLI's defaults
  double worst_ms = 0.0;
  perception::SceneResult last;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    auto result = perception::runScenePipeline(s.description, s.views, options);
    worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!result) {
      state.SkipWithError(result.message().c_str());
      return;
    }
    last = std::move(result).value();
    benchmark::ClobberMemory();
  }
  state.counters["worst_ms"] = worst_ms;
  double total = 0.0;
  for (const auto& fit : last.fits) {
    const double margin = s.description.findObject(fit.id) ? s.description.findObject(fit.id)->margin_m : 0.0;
    const Eigen::Vector3d fitted = (fit.box.size_m.array() - 2 * margin).matrix();
    const double cm3 = fitted.prod() * 1e6;
    state.counters[objectName(fit.id) + "_cm3"] = cm3;
    total += cm3;
  }
  state.counters["total_cm3"] = total;
  state.counters["lift_ms"] = last.times.lift_ms;
  state.counters["clean_ms"] = last.times.clean_ms;
  state.counters["plane_ms"] = last.times.plane_ms;
  state.counters["boxes_ms"] = last.times.boxes_ms;
}
BENCHMARK(BM_Tangent)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("max", maxOf);

#ifdef TANGENT_BENCH_OPEN3D
// threads: Open3D's OpenMP thread count (1 for the like-for-like figure; 0 = every core)
void BM_Open3d(benchmark::State& state) {
  const Scene& s = scene();
  const perception::PipelineOptions options;  // the same voxel and outlier parameters
  const int threads = static_cast<int>(state.range(0));
  if (!bench::setOpen3dThreads(threads) && threads != 0) {
    state.SkipWithError("Open3D's OpenMP thread count cannot be set in this build");
    return;
  }
  double worst_ms = 0.0;
  std::vector<bench::Open3dBox> boxes;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    boxes = bench::runOpen3dPipeline(s.description, s.views, options.voxel_m, options.outlier_neighbours,
                                     options.outlier_stddev);
    worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    benchmark::ClobberMemory();
  }
  bench::setOpen3dThreads(0);
  state.counters["worst_ms"] = worst_ms;
  double total = 0.0;
  for (const auto& b : boxes) {
    state.counters[objectName(b.id) + "_cm3"] = b.volume_m3 * 1e6;
    total += b.volume_m3 * 1e6;
  }
  state.counters["total_cm3"] = total;
}
BENCHMARK(BM_Open3d)->ArgName("threads")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics(
    "max", maxOf);
#endif

// The console report, plus the time of every benchmark (the median aggregate when repetitions
// ran, else the single run) and its worst_ms, for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  struct Figures {
    double time_ms = 0, worst_ms = 0;
    bool median = false;
  };
  std::map<std::string, Figures> figures;

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& run : runs) {
      if (run.error_occurred) continue;
      const bool is_median = run.aggregate_name == "median";
      if (run.run_type == Run::RT_Aggregate && !is_median && run.aggregate_name != "max") continue;
      const std::string name = run.run_name.str();
      Figures& f = figures[name];
      const double ms = run.GetAdjustedRealTime() * benchmark::GetTimeUnitMultiplier(benchmark::kMillisecond) /
                        benchmark::GetTimeUnitMultiplier(run.time_unit);
      auto worst = run.counters.find("worst_ms");
      const double w = worst == run.counters.end() ? 0.0 : worst->second.value;
      if (run.aggregate_name == "max") {
        f.worst_ms = std::max(f.worst_ms, w);
        continue;
      }
      if (is_median || !f.median) f.time_ms = ms;
      f.median |= is_median;
      f.worst_ms = std::max(f.worst_ms, w);
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  // run names carry the benchmark's options ("BM_Tangent/real_time"): ours is the one that starts so
  auto ours = reporter.figures.begin();
  while (ours != reporter.figures.end() && ours->first.rfind("BM_Tangent", 0) != 0) ++ours;
  if (ours == reporter.figures.end()) return 0;
  std::printf("\nsummary (%s):\n", ours->second.median ? "medians over the repetitions" : "single runs");
  for (const auto& [name, f] : reporter.figures)
    std::printf("  %-34s %9.2f ms   worst iteration %9.2f ms   time / ours %6.2f\n", name.c_str(), f.time_ms,
                f.worst_ms, ours->second.time_ms > 0 ? f.time_ms / ours->second.time_ms : 0.0);
  return 0;
}
