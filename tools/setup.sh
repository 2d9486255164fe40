#!/usr/bin/env bash
# Set up a Debian 12 machine for Tangent and build it. Idempotent; run as root (or with sudo).
#   bash tools/setup.sh [--no-build] [--build-dir DIR] [--target TARGET]...
# Installs every Debian package the build, the tests, the sanitizer run and the fuzzers need,
# then configures and builds into build/ (warnings are errors, as in CI): everything, or only the
# given targets (`--target tangent`: the command-line program, without the test suite).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$here/build"
do_build=1
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) do_build=0 ;;
    --build-dir) build_dir=$2; shift ;;
    --target) targets+=(--target "$2"); shift ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

packages=(
  build-essential cmake pkg-config git ca-certificates ccache python3 python3-numpy
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-websockets python3-msgpack
  libeigen3-dev libyaml-cpp-dev libcli11-dev
  libopencv-dev libpng-dev libpcl-dev libassimp-dev liburdfdom-dev libtinyxml-dev libconsole-bridge-dev
  liborocos-kdl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  libmujoco-dev python3-distributed
)

# tangent view's pages and their browser tests: three.js and puppeteer-core from npm, Debian's
# chromium. node and npm may come from elsewhere (NodeSource ships npm inside its nodejs, and
# Debian's npm would conflict with it): Debian's packages only where the commands are missing.
packages+=(chromium fonts-dejavu-core)
command -v node > /dev/null || packages+=(nodejs)
command -v npm > /dev/null || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    sudo=sudo
  else
    sudo=
  fi
  echo "setup.sh: installing ${#missing[@]} Debian packages: ${missing[*]}"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup.sh: all ${#packages[@]} Debian packages present"
fi

if [ "$do_build" -eq 1 ]; then
  jobs=$(nproc 2>/dev/null || echo 2)
  cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DTANGENT_WERROR="${TANGENT_WERROR:-ON}" -DTANGENT_BUILD_TESTS=ON
  cmake --build "$build_dir" -j "$jobs" ${targets[@]+"${targets[@]}"}
fi
