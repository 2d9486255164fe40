// Issue #10, part 4: no input makes the scene pipeline slow. Every stage of runScenePipeline on the
// inputs that once did (slow_inputs.hpp: a mask spread over metres, a million points in one
// object, every pixel a flying pixel, one mask over the whole image), as time per lifted point
// and as a ratio to the same stage's time per point on the default scene (tabletop_3cam) in the
// same run; and the cleaning stage beside PCL's VoxelGrid + StatisticalOutlierRemoval with the
// same parameters, on the same fused clouds, and the table plane beside PCL's SACSegmentation
// (when PCL was found at configure time).
// Run: bash tools/bench.sh, or
//   build-bench/tests/benchmarks/slow_input_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// BM_Stages/<input> (one thread, so that times per point compare): counters points (lifted:
// object points + background samples), pixels (over all views), and per stage <stage>_ns_pt
// (ns per lifted point) and <stage>_x (that over the default scene's, the median of three runs
// made before the benchmarks start; the summary divides the medians). Stages whose work is not
// per lifted point are also given per their own unit: the lift per image pixel (lift_ns_px,
// lift_px_x: every pixel flies in "flying", so nothing is lifted there), the fuse per fused
// object point (fuse_ns_fpt, fuse_fpt_x), and the hull per mask pixel of the objects it bounds
// (hull_ns_px, hull_px_x), against the bundled glass scene (tabletop_glass_4cam: two
// transparent objects and a dark one, hulled), since the default scene has no hull. The fuse
// copies each object's points into one block: past 32 MB (the million input), glibc maps every
// such block fresh and the copy pays the page faults (with MALLOC_MMAP_THRESHOLD_=33554432 it
// runs at the default scene's rate per point).
// BM_Clean/<input> and BM_PclClean/<input>: every fused cloud of the input cleaned; counters
// ns_pt (per raw point), ns_centroid (per voxel centroid: the outlier removal works on those,
// and a sparse cloud has nearly one per point), centroids and kept (centroids after the outlier
// removal). BM_Plane/<input> and BM_PclPlane/<input>: the table plane on the background samples
// of every view; counters points and inliers. BM_Cluster/<input> and BM_PclCluster/<input>: the
// connected components of every fused cloud, ours and PCL's EuclideanClusterExtraction; counters
// points and clusters. The summary at the end has the tables.
#include <benchmark/benchmark.h>

#ifdef TANGENT_BENCH_PCL
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>
#endif

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "detail/clusters.hpp"
#include "slow_inputs.hpp"
#include "tangent/perception/pipeline.hpp"
#include "tangent/perception/scene_description.hpp"

namespace {

using namespace tangent;

using Clock = std::chrono::steady_clock;

// "glass" (the bundled tabletop_glass_4cam: two transparent objects and a dark one, hulled) is
// the reference of the hull stage, which the default scene does not run
const char* const kInputs[] = {"default", "glass", "spread", "million", "flying", "whole"};

struct Input {
  bench::SyntheticScene scene;
  std::size_t pixels = 0;                    // image pixels over all views
  std::size_t lifted = 0;                    // liftView's points: objects and background samples
  std::size_t hull_pixels = 0;               // mask pixels, over all views, of the objects given hulls
  std::vector<perception::ObjectCloud> fused;  // fuseObjects of the lifted views: what cleaning gets
  std::size_t fused_points = 0;
  Eigen::Matrix3Xd background;               // every view's background samples: the plane's input
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  // the mean camera position
#ifdef TANGENT_BENCH_PCL
  std::vector<pcl::PointCloud<pcl::PointXYZ>::Ptr> pcl_fused;  // the same clouds in float
  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_background;
#endif
};

bench::SyntheticScene load(const std::string& name) {
  if (name == "spread") return bench::spreadScene();
  if (name == "million") return bench::millionScene();
  if (name == "flying") return bench::flyingScene();
  if (name == "whole") return bench::wholeImageScene();
  const std::string dir =
      std::string(TANGENT_SOURCE_DIR) + (name == "glass" ? "/data/scenes/tabletop_glass_4cam" : "/data/scenes/tabletop_3cam");
  bench::SyntheticScene s{perception::readSceneDescription(dir).value(), {}};
  s.views = perception::loadViews(s.description).value();
  return s;
}

// made once, outside every timed region
const Input& input(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Input>> inputs;
  auto& slot = inputs[name];
  if (slot) return *slot;
  slot = std::make_unique<Input>();
  Input& in = *slot;
  in.scene = load(name);
  perception::PipelineOptions options;
  std::vector<perception::LiftedView> lifted;
  for (const auto& view : in.scene.views) {
    in.pixels += view.depth.depth_m.size();
    lifted.push_back(perception::liftView(in.scene.description.cameras[view.camera_index], view, options));
    for (const auto& p : lifted.back().points) in.lifted += static_cast<std::size_t>(p.cols());
    in.lifted += static_cast<std::size_t>(lifted.back().background.cols());
  }
  in.fused = perception::fuseObjects(in.scene.description, lifted);
  // the hull's work grows with the masks of the objects it bounds: one run tells which those are
  const auto run = perception::runScenePipeline(in.scene.description, in.scene.views, options);
  if (run)
    for (const auto& fit : run->fits)
      if (fit.source.method == constraints::BoxSourceMethod::kHull)
        for (const auto& view : in.scene.views)
          in.hull_pixels += static_cast<std::size_t>(std::count(view.mask.ids.begin(), view.mask.ids.end(), fit.id));
  for (const auto& c : in.fused) in.fused_points += static_cast<std::size_t>(c.points_base.cols());
  Eigen::Index background = 0;
  for (const auto& l : lifted) background += l.background.cols();
  in.background.resize(3, background);
  background = 0;
  for (const auto& l : lifted) {
    in.background.middleCols(background, l.background.cols()) = l.background;
    background += l.background.cols();
    in.viewpoint += in.scene.description.cameras[l.camera_index].model.T_base_camera.translation();
  }
  in.viewpoint /= static_cast<double>(lifted.size());
#ifdef TANGENT_BENCH_PCL
  const auto toPcl = [](const Eigen::Matrix3Xd& points) {
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    cloud->reserve(static_cast<std::size_t>(points.cols()));
    for (Eigen::Index i = 0; i < points.cols(); ++i)
      cloud->push_back(pcl::PointXYZ(static_cast<float>(points(0, i)), static_cast<float>(points(1, i)),
                                     static_cast<float>(points(2, i))));
    return cloud;
  };
  for (const auto& c : in.fused) in.pcl_fused.push_back(toPcl(c.points_base));
  in.pcl_background = toPcl(in.background);
#endif
  return in;
}

constexpr int kStages = 8;
const std::array<const char*, kStages> kStageNames = {"lift", "consistency", "fuse", "clean",
                                                      "plane", "boxes", "hull", "silhouette"};
std::array<double, kStages> stageMs(const perception::StageTimes& t) {
  return {t.lift_ms, t.consistency_ms, t.fuse_ms, t.clean_ms, t.plane_ms, t.boxes_ms, t.hull_ms, t.silhouette_ms};
}

struct PerPoint {
  std::array<double, kStages> ns_pt{};
  double lift_ns_px = 0;
  double hull_ns_px = 0;  // per mask pixel of the hulled objects
  double fuse_ns_fpt = 0;  // per fused point (object points only: the lifted points hold the background too)
};

// mean stage times of `iterations` runs, per lifted point and per pixel
PerPoint perPoint(const Input& in, const std::array<double, kStages>& ms_sum, double iterations) {
  PerPoint p;
  const double points = static_cast<double>(std::max<std::size_t>(in.lifted, 1));
  for (int s = 0; s < kStages; ++s) p.ns_pt[static_cast<std::size_t>(s)] = ms_sum[static_cast<std::size_t>(s)] / iterations * 1e6 / points;
  p.lift_ns_px = ms_sum[0] / iterations * 1e6 / static_cast<double>(in.pixels);
  if (in.fused_points > 0) p.fuse_ns_fpt = ms_sum[2] / iterations * 1e6 / static_cast<double>(in.fused_points);
  if (in.hull_pixels > 0) p.hull_ns_px = ms_sum[6] / iterations * 1e6 / static_cast<double>(in.hull_pixels);
  return p;
}

perception::PipelineOptions stageOptions() {
  perception::PipelineOptions options;  // the CLI's defaults
  options.threads = 1;                  // times per point compare only on one thread
  return options;
}

// The reference of the <stage>_x counters: the default scene's figures in this run (the glass
// scene's for hull_px_x), the median of three runs made before the benchmarks start.
PerPoint referenceFigures(const std::string& name) {
  const Input& in = input(name);
  std::array<std::vector<double>, kStages> runs;
  for (int i = 0; i < 3; ++i) {
    const auto r = perception::runScenePipeline(in.scene.description, in.scene.views, stageOptions());
    const auto ms = stageMs(r.value().times);
    for (int s = 0; s < kStages; ++s) runs[static_cast<std::size_t>(s)].push_back(ms[static_cast<std::size_t>(s)]);
  }
  std::array<double, kStages> median{};
  for (int s = 0; s < kStages; ++s) {
    auto& v = runs[static_cast<std::size_t>(s)];
    std::nth_element(v.begin(), v.begin() + 1, v.end());
    median[static_cast<std::size_t>(s)] = v[1];
  }
  return perPoint(in, median, 1);
}

const PerPoint& defaultFigures() {
  static const PerPoint figures = referenceFigures("default");
  return figures;
}

const PerPoint& glassFigures() {
  static const PerPoint figures = referenceFigures("glass");
  return figures;
}

void BM_Stages(benchmark::State& state, const std::string& name) {
  const Input& in = input(name);
  const auto options = stageOptions();
  std::array<double, kStages> sum{};
  double iterations = 0;
  for (auto _ : state) {
    auto result = perception::runScenePipeline(in.scene.description, in.scene.views, options);
    if (!result) {
      state.SkipWithError(result.message().c_str());
      return;
    }
    const auto ms = stageMs(result->times);
    for (int s = 0; s < kStages; ++s) sum[static_cast<std::size_t>(s)] += ms[static_cast<std::size_t>(s)];
    ++iterations;
    benchmark::DoNotOptimize(result);
  }
  const PerPoint mine = perPoint(in, sum, iterations);
  const PerPoint& reference = defaultFigures();
  state.counters["points"] = static_cast<double>(in.lifted);
  state.counters["pixels"] = static_cast<double>(in.pixels);
  const auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  for (int s = 0; s < kStages; ++s) {
    const std::size_t k = static_cast<std::size_t>(s);
    state.counters[std::string(kStageNames[k]) + "_ns_pt"] = mine.ns_pt[k];
    state.counters[std::string(kStageNames[k]) + "_x"] = ratio(mine.ns_pt[k], reference.ns_pt[k]);
  }
  state.counters["lift_ns_px"] = mine.lift_ns_px;
  state.counters["lift_px_x"] = ratio(mine.lift_ns_px, reference.lift_ns_px);
  state.counters["fused_points"] = static_cast<double>(in.fused_points);
  state.counters["fuse_ns_fpt"] = mine.fuse_ns_fpt;
  state.counters["fuse_fpt_x"] = ratio(mine.fuse_ns_fpt, reference.fuse_ns_fpt);
  state.counters["hull_pixels"] = static_cast<double>(in.hull_pixels);
  state.counters["hull_ns_px"] = mine.hull_ns_px;
  state.counters["hull_px_x"] = ratio(mine.hull_ns_px, glassFigures().hull_ns_px);
}

// every fused cloud of the input through cleanCloud (copies made outside the timed region)
void BM_Clean(benchmark::State& state, const std::string& name) {
  const Input& in = input(name);
  const perception::PipelineOptions options;
  std::size_t centroids = 0, kept = 0;
  double ns = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<perception::ObjectCloud> clouds = in.fused;
    state.ResumeTiming();
    const auto t0 = Clock::now();
    for (auto& c : clouds) perception::cleanCloud(&c, options);
    ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    state.PauseTiming();
    kept = 0;
    for (const auto& c : clouds) kept += static_cast<std::size_t>(c.fit_points.cols());
    clouds.clear();
    state.ResumeTiming();
  }
  // centroids before the outlier removal: the voxel grid alone
  perception::PipelineOptions grid_only = options;
  grid_only.outlier_neighbours = 0;
  std::vector<perception::ObjectCloud> clouds = in.fused;
  for (auto& c : clouds) {
    perception::cleanCloud(&c, grid_only);
    centroids += static_cast<std::size_t>(c.fit_points.cols());
  }
  state.counters["points"] = static_cast<double>(in.fused_points);
  state.counters["centroids"] = static_cast<double>(centroids);
  state.counters["kept"] = static_cast<double>(kept);
  const double per_iteration = ns / static_cast<double>(state.iterations());
  state.counters["ns_pt"] = per_iteration / static_cast<double>(std::max<std::size_t>(in.fused_points, 1));
  state.counters["ns_centroid"] = per_iteration / static_cast<double>(std::max<std::size_t>(centroids, 1));
}

#ifdef TANGENT_BENCH_PCL
// PCL's path with the same parameters: VoxelGrid (4 mm leaves), then StatisticalOutlierRemoval
// (k = 16, 2.5 sigma) on the voxel centroids. It stops there: ours also carries the decision back
// to the raw points (points_base), which PCL's two filters do not do, so this favours PCL a little.
void BM_PclClean(benchmark::State& state, const std::string& name) {
  const Input& in = input(name);
  const perception::PipelineOptions options;
  std::size_t centroids = 0, kept = 0;
  pcl::PointCloud<pcl::PointXYZ>::Ptr grid = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::Indices inliers;
  double ns = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    centroids = kept = 0;
    for (const auto& cloud : in.pcl_fused) {
      if (cloud->empty()) continue;
      pcl::VoxelGrid<pcl::PointXYZ> voxels;
      const auto leaf = static_cast<float>(options.voxel_m);
      voxels.setLeafSize(leaf, leaf, leaf);
      voxels.setInputCloud(cloud);
      voxels.filter(*grid);
      centroids += grid->size();
      // ours skips the removal when there are no more centroids than neighbours
      if (grid->size() <= static_cast<std::size_t>(options.outlier_neighbours)) {
        kept += grid->size();
        continue;
      }
      pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
      sor.setInputCloud(grid);
      sor.setMeanK(options.outlier_neighbours);
      sor.setStddevMulThresh(options.outlier_stddev);
      sor.filter(inliers);
      kept += inliers.size();
    }
    benchmark::DoNotOptimize(inliers.data());
    ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
  }
  state.counters["points"] = static_cast<double>(in.fused_points);
  state.counters["centroids"] = static_cast<double>(centroids);
  state.counters["kept"] = static_cast<double>(kept);
  const double per_iteration = ns / static_cast<double>(state.iterations());
  state.counters["ns_pt"] = per_iteration / static_cast<double>(std::max<std::size_t>(in.fused_points, 1));
  state.counters["ns_centroid"] = per_iteration / static_cast<double>(std::max<std::size_t>(centroids, 1));
}
#endif

// connected components of every fused cloud (what the fuse stage runs on an object one camera
// sees: 26-connected cells of cluster_cell_m); counters points and clusters
void BM_Cluster(benchmark::State& state, const std::string& name) {
  const Input& in = input(name);
  const perception::PipelineOptions options;
  std::size_t clusters = 0;
  for (auto _ : state) {
    clusters = 0;
    for (const auto& c : in.fused) {
      if (c.points_base.cols() == 0) continue;
      const auto label = perception::internal::clusterLabels(c.points_base, options.cluster_cell_m);
      clusters += *std::max_element(label.begin(), label.end()) + std::size_t{1};
      benchmark::DoNotOptimize(label.data());
    }
  }
  state.counters["points"] = static_cast<double>(in.fused_points);
  state.counters["clusters"] = static_cast<double>(clusters);
}

#ifdef TANGENT_BENCH_PCL
// PCL's Euclidean clustering with the tolerance of one cell (every PCL cluster lies inside one of
// ours: multiview_test.cpp, ClustersAreUnionsOfPclEuclideanClusters), its k-d tree built inside
void BM_PclCluster(benchmark::State& state, const std::string& name) {
  const Input& in = input(name);
  const perception::PipelineOptions options;
  std::size_t clusters = 0;
  for (auto _ : state) {
    clusters = 0;
    for (const auto& cloud : in.pcl_fused) {
      if (cloud->empty()) continue;
      pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
      auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
      extraction.setClusterTolerance(options.cluster_cell_m);
      extraction.setMinClusterSize(1);
      extraction.setMaxClusterSize(std::numeric_limits<pcl::uindex_t>::max());
      extraction.setSearchMethod(tree);
      extraction.setInputCloud(cloud);
      std::vector<pcl::PointIndices> found;
      extraction.extract(found);
      clusters += found.size();
    }
  }
  state.counters["points"] = static_cast<double>(in.fused_points);
  state.counters["clusters"] = static_cast<double>(clusters);
}
#endif

// the table plane on every view's background samples (the pipeline's plane stage)
void BM_Plane(benchmark::State& state, const std::string& name) {
  const Input& in = input(name);
  const perception::PipelineOptions options;
  std::size_t inliers = 0;
  for (auto _ : state) {
    auto plane = perception::detectPlane(in.background, in.viewpoint, options, &inliers);
    benchmark::DoNotOptimize(plane);
  }
  state.counters["points"] = static_cast<double>(in.background.cols());
  state.counters["inliers"] = static_cast<double>(inliers);
}

#ifdef TANGENT_BENCH_PCL
// PCL's plane with the parameters the tests compare against: SACSegmentation, RANSAC, 8 mm,
// at most 500 iterations (PCL's adaptive count), least-squares refinement of the coefficients
void BM_PclPlane(benchmark::State& state, const std::string& name) {
  const Input& in = input(name);
  const perception::PipelineOptions options;
  pcl::PointIndices inliers;
  for (auto _ : state) {
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(options.plane_threshold_m);
    seg.setMaxIterations(500);
    seg.setInputCloud(in.pcl_background);
    pcl::ModelCoefficients coefficients;
    seg.segment(inliers, coefficients);
    benchmark::DoNotOptimize(coefficients.values.data());
  }
  state.counters["points"] = static_cast<double>(in.background.cols());
  state.counters["inliers"] = static_cast<double>(inliers.indices.size());
}
#endif

// The console report, plus every run's counters (the median aggregate when repetitions ran, else
// the single run), for the summary tables.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  struct Figures {
    double time_ms = 0;
    std::map<std::string, double> counters;
    bool median = false;
  };
  std::map<std::string, Figures> figures;

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& run : runs) {
      if (run.error_occurred) continue;
      const bool is_median = run.aggregate_name == "median";
      if (run.run_type == Run::RT_Aggregate && !is_median) continue;
      std::string name = run.run_name.str();
      if (const auto slash = name.rfind("/real_time"); slash != std::string::npos) name.erase(slash);
      Figures& f = figures[name];
      if (f.median && !is_median) continue;
      f.median = is_median;
      f.time_ms = run.GetAdjustedRealTime() * benchmark::GetTimeUnitMultiplier(benchmark::kMillisecond) /
                  benchmark::GetTimeUnitMultiplier(run.time_unit);
      for (const auto& [key, counter] : run.counters) f.counters[key] = counter.value;
    }
  }
};

// The table of BM_<what>/<input> beside BM_Pcl<what>/<input>: points, both times, their ratio,
// and the `count` counter of both (clusters, inliers)
void printPclPairs(const SummaryReporter& reporter, const std::string& what, const char* title, const std::string& count) {
  bool header = false;
  for (const char* name : kInputs) {
    const auto ours = reporter.figures.find("BM_" + what + "/" + name);
    if (ours == reporter.figures.end()) continue;
    const auto theirs = reporter.figures.find("BM_Pcl" + what + "/" + name);
    if (!header) {
      std::printf("\n  %s\n", title);
      std::printf("  %-8s %9s %9s %9s %8s %16s\n", "input", "points", "ours ms", "PCL ms", "ours/PCL", (count + " ours/PCL").c_str());
      header = true;
    }
    const auto& o = ours->second;
    std::printf("  %-8s %9.0f %9.2f", name, o.counters.at("points"), o.time_ms);
    if (theirs != reporter.figures.end()) {
      const auto& t = theirs->second;
      std::printf(" %9.2f %8.3f %9.0f/%.0f\n", t.time_ms, t.time_ms > 0 ? o.time_ms / t.time_ms : 0.0, o.counters.at(count),
                  t.counters.at(count));
    } else {
      std::printf(" %9s\n", "(no PCL)");
    }
  }
}

void printSummary(const SummaryReporter& reporter) {
  const auto find = [&](const std::string& name) -> const SummaryReporter::Figures* {
    auto it = reporter.figures.find(name);
    return it == reporter.figures.end() ? nullptr : &it->second;
  };
  bool median = false;
  for (const auto& [name, f] : reporter.figures) median |= f.median;
  std::printf("\nsummary (%s; one thread):\n", median ? "medians over the repetitions" : "single runs");
  bool stages_header = false;
  for (const char* name : kInputs) {
    const auto* f = find(std::string("BM_Stages/") + name);
    if (!f) continue;
    if (!stages_header) {
      std::printf("  %-8s %10s %10s  %-12s %10s %9s %10s\n", "input", "points", "pixels", "stage", "ms", "ns/point",
                  "x default");
      stages_header = true;
    }
    const double points = f->counters.at("points"), pixels = f->counters.at("pixels");
    // the ratio of the medians when the default scene ran too, else the counter's (against the
    // reference runs made before the benchmarks)
    const auto* d = find("BM_Stages/default");
    const auto ratio = [&](const std::string& key, const std::string& counter) {
      return d ? (d->counters.at(key) > 0 ? f->counters.at(key) / d->counters.at(key) : 0.0) : f->counters.at(counter);
    };
    for (std::size_t s = 0; s < kStages; ++s) {
      const double ns_pt = f->counters.at(std::string(kStageNames[s]) + "_ns_pt");
      const double ms = ns_pt * std::max(points, 1.0) * 1e-6;
      const double x = ratio(std::string(kStageNames[s]) + "_ns_pt", std::string(kStageNames[s]) + "_x");
      if (points > 0 && x > 0)
        std::printf("  %-8s %10.0f %10.0f  %-12s %10.2f %9.1f %10.2f\n", s == 0 ? name : "", points, pixels,
                    kStageNames[s], ms, ns_pt, x);
      else if (points > 0)  // the default scene does not run this stage (the hull)
        std::printf("  %-8s %10.0f %10.0f  %-12s %10.2f %9.1f %10s\n", s == 0 ? name : "", points, pixels,
                    kStageNames[s], ms, ns_pt, "-");
      else
        std::printf("  %-8s %10.0f %10.0f  %-12s %10.2f %9s %10s\n", s == 0 ? name : "", points, pixels, kStageNames[s],
                    ms, "-", "-");
    }
    std::printf("  %-8s %10s %10s  %-12s %10s %9.1f %10.2f   (lift per image pixel)\n", "", "", "", "lift/px", "",
                f->counters.at("lift_ns_px"), ratio("lift_ns_px", "lift_px_x"));
    if (f->counters.at("fused_points") > 0)
      std::printf("  %-8s %10s %10.0f  %-12s %10s %9.1f %10.2f   (fuse per fused object point)\n", "", "",
                  f->counters.at("fused_points"), "fuse/fused", "", f->counters.at("fuse_ns_fpt"),
                  ratio("fuse_ns_fpt", "fuse_fpt_x"));
    if (f->counters.at("hull_pixels") > 0) {
      const auto* g = find("BM_Stages/glass");
      const double x = g && g->counters.at("hull_ns_px") > 0 ? f->counters.at("hull_ns_px") / g->counters.at("hull_ns_px")
                                                              : f->counters.at("hull_px_x");
      std::printf("  %-8s %10s %10.0f  %-12s %10s %9.1f %10.2f   (hull per mask pixel of hulled objects, x glass)\n", "",
                  "", f->counters.at("hull_pixels"), "hull/px", "", f->counters.at("hull_ns_px"), x);
    }
  }
  bool header = false;
  const auto* reference = find("BM_Clean/default");
  for (const char* name : kInputs) {
    const auto* ours = find(std::string("BM_Clean/") + name);
    if (!ours) continue;
    const auto* theirs = find(std::string("BM_PclClean/") + name);
    if (!header) {
      std::printf("\n  cleaning, every fused cloud: ours (cleanCloud) vs PCL (VoxelGrid + StatisticalOutlierRemoval)\n");
      std::printf("  %-8s %9s %9s %9s %8s %8s %9s %9s %9s %8s %13s\n", "input", "points", "centroids", "ours ms",
                  "ns/point", "x deflt", "ns/centr", "x deflt", "PCL ms", "ours/PCL", "kept ours/PCL");
      header = true;
    }
    const auto x = [&](const char* key) {
      return reference && reference->counters.at(key) > 0 ? ours->counters.at(key) / reference->counters.at(key) : 0.0;
    };
    if (ours->counters.at("points") == 0) {
      std::printf("  %-8s %9.0f %9.0f %9.2f   (nothing lifted)\n", name, 0.0, 0.0, ours->time_ms);
      continue;
    }
    std::printf("  %-8s %9.0f %9.0f %9.2f %8.1f %8.2f %9.1f %9.2f", name, ours->counters.at("points"),
                ours->counters.at("centroids"), ours->time_ms, ours->counters.at("ns_pt"), x("ns_pt"),
                ours->counters.at("ns_centroid"), x("ns_centroid"));
    if (theirs)
      std::printf(" %9.2f %8.3f %6.0f/%.0f\n", theirs->time_ms, theirs->time_ms > 0 ? ours->time_ms / theirs->time_ms : 0.0,
                  ours->counters.at("kept"), theirs->counters.at("kept"));
    else
      std::printf(" %9s\n", "(no PCL)");
  }
  printPclPairs(reporter, "Cluster", "connected components, every fused cloud: ours (2 cm cells) vs PCL (EuclideanClusterExtraction, 2 cm)",
                "clusters");
  printPclPairs(reporter, "Plane", "table plane, every view's background samples: ours (detectPlane) vs PCL (SACSegmentation, RANSAC)",
                "inliers");
}


// BM_<what>/<input> for every input, and BM_Pcl<what>/<input> beside it when `pcl` is given and
// PCL was found
void registerOn(const std::vector<std::string>& inputs, const std::string& what,
                void (*ours)(benchmark::State&, const std::string&),
                void (*pcl)(benchmark::State&, const std::string&) = nullptr) {
  for (const std::string& n : inputs) {
    benchmark::RegisterBenchmark(("BM_" + what + "/" + n).c_str(), [ours, n](benchmark::State& s) { ours(s, n); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    if (pcl)
      benchmark::RegisterBenchmark(("BM_Pcl" + what + "/" + n).c_str(), [pcl, n](benchmark::State& s) { pcl(s, n); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  }
}

#ifdef TANGENT_BENCH_PCL
constexpr auto kPclClean = &BM_PclClean;
constexpr auto kPclCluster = &BM_PclCluster;
constexpr auto kPclPlane = &BM_PclPlane;
#else
constexpr void (*kPclClean)(benchmark::State&, const std::string&) = nullptr;
constexpr void (*kPclCluster)(benchmark::State&, const std::string&) = nullptr;
constexpr void (*kPclPlane)(benchmark::State&, const std::string&) = nullptr;
#endif

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> all(std::begin(kInputs), std::end(kInputs));
  registerOn(all, "Stages", &BM_Stages);
  registerOn(all, "Clean", &BM_Clean, kPclClean);
  // clustering: the inputs whose objects one camera sees (spread, whole), and the glass scene;
  // PCL's radius searches on the dense clouds of the default scene and the million input would
  // take minutes (a 2 cm ball holds hundreds of their points)
  registerOn({"glass", "spread", "whole"}, "Cluster", &BM_Cluster, kPclCluster);
  // the plane: the inputs with a background (the default scene, the spread and million views)
  registerOn({"default", "spread", "million"}, "Plane", &BM_Plane, kPclPlane);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  defaultFigures();  // the references, before any benchmark runs
  glassFigures();
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  printSummary(reporter);
  return 0;
}
