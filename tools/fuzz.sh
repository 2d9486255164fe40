#!/usr/bin/env bash
# Build the libFuzzer targets with clang (ASan + UBSan) and run each for a bounded time.
#   bash tools/fuzz.sh [--seconds N] [--build-dir DIR] [TARGET...]
# Seeds: the valid samples in data/ and the malformed corpus in tests/. A crash, a timeout or a
# sanitizer report makes the run fail; the reproducer is left in the build folder.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=30
build_dir="$here/build-fuzz"
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds=$2; shift ;;
    --build-dir) build_dir=$2; shift ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option '$1'" >&2; exit 2 ;;
    *) targets+=("$1") ;;
  esac
  shift
done
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_constraints fuzz_spheres fuzz_robot fuzz_scene fuzz_timestamps fuzz_intrinsics fuzz_calib fuzz_ingest fuzz_robot_link)

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (bash tools/setup.sh installs it)" >&2; exit 1; }
jobs=$(nproc 2>/dev/null || echo 2)
CC=clang CXX=clang++ cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTANGENT_BUILD_FUZZERS=ON -DTANGENT_BUILD_TESTS=OFF
cmake --build "$build_dir" -j "$jobs" --target "${targets[@]}"

seeds=("$here/data/samples" "$here/data/samples/scene" "$here/data/robots/fr3"
       "$here/tests/constraints/testdata/malformed" "$here/tests/perception/testdata/malformed"
       "$here/data/calib" "$here/tests/calib/testdata" "$here/tests/live/testdata/ingest")
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$here/tools/lsan.supp
for t in "${targets[@]}"; do
  corpus="$build_dir/corpus/$t"
  mkdir -p "$corpus" "$build_dir/artifacts"
  echo "fuzz.sh: $t for ${seconds}s"
  # only the YAML, CSV and ingest message (.bin) files are seeds; URDFs and PNGs would only slow the start
  seed_dir="$build_dir/seeds"
  rm -rf "$seed_dir"; mkdir -p "$seed_dir"
  for d in "${seeds[@]}"; do cp "$d"/*.yaml "$d"/*.csv "$d"/*.bin "$seed_dir"/ 2>/dev/null || true; done
  log="$build_dir/$t.log"
  # the fuzzer's own exit status decides (a crash, leak, timeout or sanitizer report is non-zero)
  status=0
  "$build_dir/tests/fuzz/$t" -max_total_time="$seconds" -max_len=8192 -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build_dir/artifacts/$t-" \
    "$corpus" "$seed_dir" > "$log" 2>&1 || status=$?
  grep -E "^(stat::number_of_executed_units|INFO: Seed)" "$log" || true
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$log" >&2
    echo "fuzz.sh: $t failed (exit $status); reproducer in $build_dir/artifacts/" >&2
    exit 1
  fi
done
echo "fuzz.sh: all targets ran clean"
