#!/usr/bin/env bash
# Build the tests of code that threads share (the worker pool, the producer/consumer hand-offs,
# live mode's snapshot hand-off to the filter, and live mode's tests: the ingest server on its own
# thread, the perception worker pool)
# with ThreadSanitizer and run them, repeated, so that a missing memory order shows as a report.
#   bash tools/tsan.sh [BUILD_DIR]     (default build-tsan/)
# Any report fails the run (halt_on_error).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${1:-$here/build-tsan}
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTANGENT_TSAN=ON \
  -DTANGENT_WERROR=ON -DTANGENT_BUILD_TESTS=ON
cmake --build "$build_dir" -j "$jobs" --target core_tests live_handoff_tests live_tests
# tools/tsan.supp: reports inside OpenCV, TBB and GDAL only (not built with ThreadSanitizer)
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$here/tools/tsan.supp"
"$build_dir/tests/core_tests" --gtest_filter='TripleBuffer.*:ParallelFor.*:NewestSlot.*' --gtest_repeat=20 --gtest_brief=1
# live mode's hand-off: a perception thread publishing snapshots, the control thread stepping the filter
"$build_dir/tests/live_handoff_tests" --gtest_repeat=3 --gtest_brief=1
# live mode: ingest server and sender threads, the live perception pipeline's worker threads
"$build_dir/tests/live_tests" --gtest_brief=1
