#!/usr/bin/env bash
# Build the Google Benchmark targets in Release and run them.
#   bash tools/bench.sh [--smoke] [BENCHMARK ARGS...]
# --smoke runs each benchmark briefly (CI keeps them compiling and running); without it, 20
# repetitions with median and max, the figures quoted in notes.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$here/build-bench"
args=(--benchmark_repetitions=20 --benchmark_report_aggregates_only=true)
if [ "${1:-}" = "--smoke" ]; then
  args=(--benchmark_min_time=0.01)
  shift
fi
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DTANGENT_BUILD_BENCHMARKS=ON -DTANGENT_BUILD_TESTS=OFF
cmake --build "$build_dir" -j "$jobs" --target kinematics_benchmark filter_benchmark
for b in kinematics_benchmark filter_benchmark; do
  "$build_dir/tests/benchmarks/$b" "${args[@]}" "$@"
done
