#!/usr/bin/env bash
# Build the test suite with AddressSanitizer + UndefinedBehaviorSanitizer and run it.
#   bash tools/sanitize.sh [BUILD_DIR]     (default build-asan/)
# Any sanitizer report fails the run (-fno-sanitize-recover, halt_on_error).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${1:-$here/build-asan}
jobs=$(nproc 2>/dev/null || echo 2)
# The Python module is left out: an instrumented extension needs the ASan runtime preloaded into
# python3 (the bindings are tested in the normal suite, python.*).
# optimised: the sphere-cover tests are numerical and would take minutes at -O0
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTANGENT_SANITIZE=ON \
  -DTANGENT_WERROR=ON -DTANGENT_BUILD_TESTS=ON -DTANGENT_BUILD_PYTHON=OFF
cmake --build "$build_dir" -j "$jobs"
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$here/tools/lsan.supp
# the install test builds an uninstrumented consumer, and the heavy sphere-cover tests take
# minutes under ASan; both run in the normal suite
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" -LE "install|heavy"
