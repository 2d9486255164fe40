#!/usr/bin/env bash
# Checks on the test suite itself, run by ctest (lint.tests):
#  1. every library source file has its test file: LIB/src/NAME.cpp -> tests/LIB/NAME_test.cpp
#     (constraints/core/src -> tests/core, perception/src/detail -> tests/perception);
#  2. no test draws from the global std::rand() (Eigen's Random() does): tests are seeded, so a
#     failure can be replayed; tests/common/seeded_random.hpp has the seeded replacements.
#   bash tools/lint_tests.sh [SOURCE_DIR]
set -euo pipefail
root=${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
cd "$root"
status=0
check_dir() {  # SRC_DIR TEST_DIR
  local src
  for src in "$1"/*.cpp; do
    [ -e "$src" ] || continue
    local name test
    name=$(basename "$src" .cpp)
    test="$2/${name}_test.cpp"
    if [ ! -e "$test" ]; then
      echo "lint: $src has no test file $test"
      status=1
    fi
  done
}
check_dir constraints/core/src tests/core
check_dir constraints/src tests/constraints
check_dir calib/src tests/calib
check_dir perception/src tests/perception
check_dir perception/src/detail tests/perception
check_dir live/src tests/live
check_dir tools/eval/src tests/eval

if hits=$(grep -rnE '(::Random\(|[^_a-zA-Z]s?rand\()' tests --include='*.cpp' --include='*.hpp' |
          grep -v '^tests/common/seeded_random.hpp:'); then
  echo "lint: unseeded randomness (use tests/common/seeded_random.hpp or a seeded std::mt19937):"
  echo "$hits"
  status=1
fi
[ "$status" -eq 0 ] && echo "lint: ok"
exit "$status"
