#!/usr/bin/env bash
# Runs every benchmark built in BUILD_DIR/bench and prints their tables.
set -euo pipefail
build=${1:-build}
echo "machine: $(nproc) cores, $(uname -m)"
for b in "$build"/bench/*_bench; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  "$b" --benchmark_counters_tabular=true
done
