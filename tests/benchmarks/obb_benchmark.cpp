// Box fitting on 5,000 noisy points of a box surface (a fused object cloud): min-volume vs
// gravity-aligned vs PCA. Frozen inputs (seeded); run: build with -DTANGENT_BUILD_BENCHMARKS=ON, then
//   obb_benchmark --benchmark_repetitions=20 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include <random>

#include "tangent/perception/oriented_box.hpp"

namespace {

using tangent::perception::BoxFitOptions;
using tangent::perception::BoxMethod;

// n points on the six faces of a 0.2 x 0.1 x 0.06 m box, rotated, 1 mm Gaussian noise
Eigen::Matrix3Xd noisyBox(int n) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.001);
  const Eigen::Vector3d half(0.1, 0.05, 0.03);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::Matrix3Xd points(3, n);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p(half.x() * u(rng), half.y() * u(rng), half.z() * u(rng));
    const int face = i % 3;
    p(face) = (i % 2 ? 1.0 : -1.0) * half(face);
    points.col(i) = R * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) + Eigen::Vector3d(0.5, 0.1, 0.05);
  }
  return points;
}

void fit(benchmark::State& state, BoxMethod method) {
  const Eigen::Matrix3Xd points = noisyBox(static_cast<int>(state.range(0)));
  BoxFitOptions options;
  options.method = method;
  double volume = 0.0;
  for (auto _ : state) {
    auto box = tangent::perception::fitBox(points, options);
    benchmark::DoNotOptimize(box);
    volume = box.value().volume();
  }
  state.counters["volume_cm3"] = volume * 1e6;
}

void BM_MinVolume(benchmark::State& state) { fit(state, BoxMethod::kMinVolume); }
void BM_GravityAligned(benchmark::State& state) { fit(state, BoxMethod::kGravityAligned); }
void BM_Pca(benchmark::State& state) { fit(state, BoxMethod::kPca); }

BENCHMARK(BM_MinVolume)->Arg(500)->Arg(5000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GravityAligned)->Arg(5000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Pca)->Arg(5000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
