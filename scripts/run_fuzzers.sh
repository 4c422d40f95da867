#!/usr/bin/env bash
# Runs every libFuzzer target built in BUILD_DIR/tests/fuzz for SECONDS each
# (make fuzz: 60), each with its own corpus directory kept under
# BUILD_DIR/fuzz-corpus (so later runs start from what earlier ones found).
# Fails on the first target that crashes, leaks or times out; prints one line
# per target and "N passed, N failed".
set -u
build=${1:-build-fuzz}
seconds=${2:-60}
passed=0
failed=0
shopt -s nullglob
targets=("$build"/tests/fuzz/*_fuzz)
if [ ${#targets[@]} -eq 0 ]; then
  echo "no fuzz targets in $build/tests/fuzz (build them with make fuzz)"
  exit 1
fi
for target in "${targets[@]}"; do
  [ -x "$target" ] || continue
  name=$(basename "$target")
  corpus="$build/fuzz-corpus/$name"
  mkdir -p "$corpus"
  log="$build/fuzz-corpus/$name.log"
  # -rss_limit_mb: a reader that allocates what a header announces fails here.
  if "$target" "$corpus" -max_total_time="$seconds" -timeout=10 \
       -rss_limit_mb=2048 -print_final_stats=1 > "$log" 2>&1; then
    runs=$(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
    echo "ok    $name: ${runs:-?} inputs in ${seconds}s"
    passed=$((passed + 1))
  else
    echo "FAIL  $name (log: $log)"
    grep -m5 -E 'ERROR|SUMMARY|Test unit written' "$log" | sed 's/^/      /'
    failed=$((failed + 1))
  fi
done
echo "fuzz: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
