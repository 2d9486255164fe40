#!/usr/bin/env bash
# A robot-side process links the filter on a machine without OpenCV, libpng or PCL:
# makes a bare Debian 12 root (debootstrap minbase) with only the packages tangent::constraints
# needs, installs this build's package into it, then builds and runs tests/install/robot_process
# there (find_package(tangent COMPONENTS constraints)). Needs root and the Debian mirror.
#   bash tools/check_robot_process.sh [--build-dir DIR] [--root DIR]
# The root is kept and reused on the next run (its packages are checked again).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$here/build"
root=/tmp/tangent-robot-process-root
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir=$2; shift ;;
    --root) root=$2; shift ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "check_robot_process.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[ -f "$build_dir/CMakeCache.txt" ] || { echo "check_robot_process.sh: $build_dir is not a build folder" >&2; exit 2; }
command -v debootstrap >/dev/null || DEBIAN_FRONTEND=noninteractive apt-get install -y -q debootstrap

if [ ! -x "$root/usr/bin/apt-get" ]; then
  echo "+ debootstrap --variant=minbase bookworm $root"
  debootstrap --variant=minbase bookworm "$root" http://deb.debian.org/debian >/dev/null
fi
cp /etc/resolv.conf "$root/etc/resolv.conf"
mountpoint -q "$root/proc" || mount --bind /proc "$root/proc"
mountpoint -q "$root/dev" || mount --bind /dev "$root/dev"
trap 'umount "$root/proc" "$root/dev" 2>/dev/null || true' EXIT

# exactly what tangent::constraints needs: a compiler, CMake, Eigen, yaml-cpp, urdfdom, TinyXML
chroot "$root" bash -c 'apt-get update -q >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
  --no-install-recommends build-essential cmake libeigen3-dev libyaml-cpp-dev liburdfdom-dev libtinyxml-dev \
  libconsole-bridge-dev >/dev/null'
for absent in libopencv-dev libpng-dev libpcl-dev libassimp-dev; do
  if chroot "$root" dpkg-query -W -f='${Status}' "$absent" 2>/dev/null | grep -q "install ok installed"; then
    echo "check_robot_process.sh: $absent is installed in $root; the check needs a root without it" >&2
    exit 1
  fi
done

work="$root/opt/tangent-check"
rm -rf "$work"
mkdir -p "$work/data"
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cp -a "$here/tests/install/robot_process" "$work/src"
cp -a "$here/data/robots" "$here/data/samples" "$here/data/filters" "$work/data/"
chroot "$root" bash -c 'cd /opt/tangent-check &&
  cmake -S src -B build -DCMAKE_PREFIX_PATH=/opt/tangent-check/prefix >/dev/null &&
  cmake --build build >/dev/null &&
  ./build/robot_process data/robots/fr3/fr3.yaml data/samples/constraints.yaml data/filters/pick_fr3.yaml'
echo "check_robot_process.sh: ok (no OpenCV, libpng, PCL or assimp in $root)"
