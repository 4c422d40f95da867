#!/usr/bin/env bash
# Installs plantkit from BUILD_DIR into a scratch prefix, builds examples/cmake-find-package against
# it with find_package(plantkit), and runs it on the bundled apple tree.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
work="$build/find_package_check"
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" > /dev/null
cmake -S "$src/examples/cmake-find-package" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/consumer" > "$work/build.log"
"$work/consumer/count_axes" "$work/prefix/share/plantkit/agraf.mtg"
