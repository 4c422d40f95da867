#!/usr/bin/env bash
# Installs plantkit from BUILD_DIR into a scratch prefix, builds examples/cmake-find-package against
# it with find_package(plantkit), and runs it on the bundled apple tree.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
# Sanitizer flags of an instrumented plantkit build (make asan): the consumer
# links the same runtimes, or the installed libraries cannot load.
sanitize=${2:-}
work="$build/find_package_check"
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" > /dev/null
cmake -S "$src/examples/cmake-find-package" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_FLAGS="$sanitize" \
  -DCMAKE_EXE_LINKER_FLAGS="$sanitize" > "$work/configure.log"
# Public headers need only Eigen: the consumer must not have to find Ceres, PCL or libusb.
for dep in Ceres PCL LIBUSB TinyGLTF; do
  if grep -q "^${dep}_DIR:\|^${dep}_FOUND:\|^${dep}_INCLUDE" "$work/consumer/CMakeCache.txt"; then
    echo "find_package(plantkit) made the consumer find $dep" >&2
    exit 1
  fi
done
cmake --build "$work/consumer" > "$work/build.log"
"$work/consumer/count_axes" "$work/prefix/share/plantkit/agraf.mtg"
