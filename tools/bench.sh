#!/usr/bin/env bash
# Build the Google Benchmark targets in Release and run them.
#   bash tools/bench.sh [--smoke] [BENCHMARK ARGS...]
# --smoke runs each benchmark briefly (CI keeps them compiling and running); without it, 20
# repetitions with median and max, the figures quoted in notes.
# scene_benchmark compares against Open3D 0.16 (Debian libopen3d-dev); it is installed here when
# missing and we run as root (CI), else scene_benchmark is built without the comparison.
# python_benchmark: a filter step through the Python module beside the C++ step (python/README.md).
# live_benchmark: live mode's frame set -> snapshot (stages) beside the offline pipeline, filter
# steps with snapshot swaps, snapshot -> visible in the filter, and the robot link's round trip.
# slow_input_benchmark times every pipeline stage on the inputs that once made it slow (a mask
# spread over metres, a million points in one object, every pixel flying, one mask over the whole
# image) against the default scene, and our cleaning and table plane beside PCL's VoxelGrid +
# StatisticalOutlierRemoval and SACSegmentation (libpcl-dev, which tools/setup.sh installs; without
# it, no PCL figures).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$here/build-bench"
args=(--benchmark_repetitions=20 --benchmark_report_aggregates_only=true)
# slow_input_benchmark's iterations take up to seconds each: 5 repetitions (medians)
slow_args=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true)
if [ "${1:-}" = "--smoke" ]; then
  # a few iterations each (one for scene_benchmark, whose iteration takes longer than this)
  args=(--benchmark_min_time=0.01)
  slow_args=("${args[@]}")
  shift
fi
if ! dpkg -s libopen3d-dev >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update
    apt-get install -y --no-install-recommends libopen3d-dev
  else
    echo "bench.sh: libopen3d-dev is not installed (and not root): scene_benchmark runs without Open3D" >&2
  fi
fi
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DTANGENT_BUILD_BENCHMARKS=ON -DTANGENT_BUILD_TESTS=OFF
cmake --build "$build_dir" -j "$jobs" --target kinematics_benchmark filter_benchmark scene_benchmark \
  slow_input_benchmark live_benchmark python_benchmark
for b in kinematics_benchmark filter_benchmark scene_benchmark live_benchmark python_benchmark; do
  "$build_dir/tests/benchmarks/$b" "${args[@]}" "$@"
done
"$build_dir/tests/benchmarks/slow_input_benchmark" "${slow_args[@]}" "$@"
