#!/usr/bin/env python3
"""Before/after table of the Google Benchmark programs two builds share.

  scripts/compare_benchmarks.py OLD_BUILD NEW_BUILD [--core 1] [--rounds 2]
      [--bench branch_mesh_bench --bench scene_io_bench ...]

Runs each program of both builds alternately (old, new, old, new, ...) pinned
to one core, 3 repetitions per run, and prints per benchmark the median CPU
time of each run and the ratio new / old of the means of those medians.
Alternating runs in one session is what makes the two comparable on a shared
machine; CPU time, not wall time, because other processes share the core's
sibling.
"""
import argparse
import json
import os
import subprocess
import sys

DEFAULT_BENCHES = ["branch_mesh_bench", "scene_io_bench", "fitting_bench"]
# Steady state for the readers: a 0.5 s minimum can stop after the first,
# cold iteration of a read that takes more than that.
EXTRA_ARGS = {"scene_io_bench": ["--benchmark_min_time=1"]}


def run(binary, core, name):
    cmd = ["taskset", "-c", str(core), binary, "--benchmark_repetitions=3",
           "--benchmark_report_aggregates_only=true",
           "--benchmark_format=json"] + EXTRA_ARGS.get(name, [])
    out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                         text=True, check=True).stdout
    # Some programs print a table of their own before the JSON.
    data = json.loads(out[out.index("{"):])
    medians = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") == "median":
            medians[b["run_name"]] = (b["cpu_time"], b["time_unit"])
    return medians


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--core", type=int, default=0)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--bench", action="append")
    args = parser.parse_args()
    benches = args.bench or DEFAULT_BENCHES
    print("machine: %d cores; pinned to core %d; %d rounds of 3 repetitions"
          % (os.cpu_count(), args.core, args.rounds))
    for name in benches:
        paths = {k: os.path.join(d, "bench", name)
                 for k, d in (("old", args.old), ("new", args.new))}
        if not all(os.access(p, os.X_OK) for p in paths.values()):
            print("skipped %s: not built in both trees" % name)
            continue
        results = {"old": [], "new": []}
        for _ in range(args.rounds):
            for which in ("old", "new"):
                results[which].append(run(paths[which], args.core, name))
        print("\n%s (median CPU time per run)\n" % name)
        print("| benchmark | old | new | new / old |")
        print("|---|---|---|---|")
        for bench in results["new"][0]:
            old = [r[bench][0] for r in results["old"] if bench in r]
            new = [r[bench][0] for r in results["new"] if bench in r]
            unit = results["new"][0][bench][1]
            ratio = (sum(new) / len(new)) / (sum(old) / len(old)) if old else None
            print("| %s | %s | %s %s | %s |" % (
                bench, " / ".join("%.3g" % v for v in old) or "-",
                " / ".join("%.3g" % v for v in new), unit,
                "%.2f" % ratio if ratio else "-"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
