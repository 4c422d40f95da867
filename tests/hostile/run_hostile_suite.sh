#!/usr/bin/env bash
# The adversarial suite: feeds every file of make_hostile_inputs (and hostile
# output paths) to the plantkit commands that read it, each run capped in time
# (timeout) and memory (ulimit -v), and checks the contract:
#   - exit 0, 1 (environment) or 2 (usage/input); never a signal, a hang
#     (timeout = 124) or an abort;
#   - on failure: at most 2 lines on stderr, each under 600 characters, with
#     no raw library text (json.exception, bad_alloc, check failed,
#     terminate called), and no output file left behind.
# Usage: run_hostile_suite.sh PLANTKIT MAKE_HOSTILE_INPUTS WORKDIR DATA_DIR
set -u
plantkit=$1
generator=$2
work=$3
data=$4
time_cap=${PLANTKIT_HOSTILE_TIMEOUT:-60}
# Address-sanitized binaries reserve terabytes of virtual memory: no -v cap.
mem_cap_kb=${PLANTKIT_HOSTILE_MEM_KB:-4194304}
if ldd "$plantkit" 2>/dev/null | grep -q libasan; then mem_cap_kb=unlimited; fi

rm -rf "$work"
mkdir -p "$work/in" "$work/out"
list=$("$generator" "$work/in") || { echo "generator failed"; exit 1; }
small="$data/digitizer/young_apple.txt"

passed=0
failed=0
check() {  # check NAME OUTPUT_FILE -- command...
  local name=$1 out=$2
  shift 3
  rm -rf "$work/out"/*
  local err="$work/stderr"
  local start=$(date +%s%N)
  ( ulimit -v "$mem_cap_kb"; exec timeout "$time_cap" "$@" ) \
    > "$work/stdout" 2> "$err" < /dev/null
  local code=$?
  local ms=$(( ($(date +%s%N) - start) / 1000000 ))
  local why=""
  if [ "$code" -ne 0 ] && [ "$code" -ne 1 ] && [ "$code" -ne 2 ]; then
    why="exit $code"
    [ "$code" -eq 124 ] && why="hang (over ${time_cap}s)"
  elif [ "$code" -ne 0 ]; then
    local lines=$(grep -c . "$err")
    if [ "$lines" -gt 2 ]; then why="$lines lines on stderr"; fi
    if awk 'length > 600 { found = 1 } END { exit !found }' "$err"; then
      why="$why, a stderr line over 600 characters"
    fi
    if grep -qiE 'json\.exception|bad_alloc|check failed|terminate called|what\(\)' "$err"; then
      why="$why, raw library message"
    fi
    if [ -n "$out" ] && [ -e "$out" ] && [ ! -p "$out" ] && [ ! -d "$out" ]; then
      why="$why, partial output $out left"
    fi
  fi
  if [ -z "$why" ]; then
    passed=$((passed + 1))
    printf 'ok    %-58s exit %d  %6d ms\n' "$name" "$code" "$ms"
  else
    failed=$((failed + 1))
    printf 'FAIL  %-58s %s\n' "$name" "$why"
    head -c 600 "$err" | sed 's/^/      /'
  fi
}

while read -r kind file; do
  base=$(basename "$file")
  case $kind in
    plant)
      check "info $base" "" -- "$plantkit" info "$file"
      check "reconstruct $base" "$work/out/p.json" -- \
        "$plantkit" reconstruct "$file" -o "$work/out/p.json"
      check "measure $base" "$work/out/t.csv" -- \
        "$plantkit" measure "$file" -o "$work/out/t.csv"
      ;;
    any)
      check "info $base" "" -- "$plantkit" info "$file"
      ;;
    csv)
      check "fit $base" "$work/out/f.json" -- \
        "$plantkit" fit "$file" --model quadratic -o "$work/out/f.json"
      ;;
    species)
      check "mesh --species $base" "$work/out/m.glb" -- \
        "$plantkit" mesh "$small" --species "$file" -o "$work/out/m.glb"
      check "fit --species $base" "$work/out/f.json" -- \
        "$plantkit" fit "$small" --model quadratic -o "$work/out/f.json" \
        --species "$file"
      ;;
  esac
done <<< "$list"

# Hostile parameters on a small file: the output budgets.
check "reconstruct --internode-count 1e6" "$work/out/p.json" -- \
  "$plantkit" reconstruct "$small" -o "$work/out/p.json" --segment equal \
  --internode-count 1000000
check "reconstruct --internode-length 1e-9" "$work/out/p.json" -- \
  "$plantkit" reconstruct "$small" -o "$work/out/p.json" --segment equal \
  --internode-length 1e-9
check "mesh 1000 x 1000 divisions" "$work/out/m.glb" -- \
  "$plantkit" mesh "$small" -o "$work/out/m.glb" --vertical-division 1000 \
  --horizon-division 1000

# Hostile output paths: never replaced, one-line refusal.
mkfifo "$work/in/out_fifo.csv"
check "measure -o FIFO" "" -- \
  "$plantkit" measure "$small" -o "$work/in/out_fifo.csv"
[ -p "$work/in/out_fifo.csv" ] || { echo "FAIL  the FIFO was replaced"; failed=$((failed + 1)); }
mkdir -p "$work/in/out_dir.csv"
check "measure -o DIRECTORY" "" -- \
  "$plantkit" measure "$small" -o "$work/in/out_dir.csv"
ln -sf /dev/null "$work/in/out_null.csv"
check "measure -o link-to-/dev/null" "" -- \
  "$plantkit" measure "$small" -o "$work/in/out_null.csv"
[ -c /dev/null ] || { echo "FAIL  /dev/null was replaced"; failed=$((failed + 1)); }
cp "$small" "$work/in/self.txt"
check "reconstruct self.txt -o self.txt" "" -- \
  "$plantkit" reconstruct "$work/in/self.txt" -o "$work/in/self.txt"
cmp -s "$small" "$work/in/self.txt" || { echo "FAIL  the input was overwritten"; failed=$((failed + 1)); }
check "demo -o ''" "" -- "$plantkit" demo -o ''

echo
echo "hostile inputs: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
