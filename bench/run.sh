#!/usr/bin/env bash
# Runs the benchmarks with repetitions and prints medians and same-run ratios, the
# figures recorded in docs/performance.md. Not part of the test suite (it takes minutes).
#   bench/run.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=$(mktemp -d)
reps=${FORMICA_BENCH_REPS:-7}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
for b in engine_bench blocks_bench; do
  [ -x "$build/bench/$b" ] || continue
  "$build/bench/$b" --benchmark_repetitions="$reps" --benchmark_enable_random_interleaving=true \
    --benchmark_report_aggregates_only=true \
    --benchmark_format=json > "$out/$b.json"
done
if [ -x "$build/bench/scenario_bench" ]; then
  "$build/bench/scenario_bench" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_format=json > "$out/scenario_bench.json"
fi
python3 - "$out" <<'PY'
import json, sys, glob, os
med = {}
for f in sorted(glob.glob(os.path.join(sys.argv[1], "*.json"))):
    for b in json.load(open(f))["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = b["run_name"]
        med[name] = b
        extra = {k: v for k, v in b.items() if k not in ("name", "run_name", "run_type", "repetitions",
                 "repetition_index", "threads", "aggregate_name", "aggregate_unit", "iterations",
                 "real_time", "cpu_time", "time_unit", "family_index", "per_family_instance_index")}
        print(f"{name:55s} real {b['real_time']:12.1f} {b['time_unit']}  cpu {b['cpu_time']:12.1f} {b['time_unit']}  " +
              " ".join(f"{k}={v:.4g}" for k, v in extra.items()))
def ratio(a, b):
    if a in med and b in med:
        print(f"ratio {a} / {b} = {med[a]['cpu_time'] / med[b]['cpu_time']:.2f} (median CPU time, same run)")
ratio("BM_Law20Diagram", "BM_Law20HandWritten")
ratio("BM_Add20Diagram", "BM_Add20HandWritten")
ratio("BM_FollowerLawDiagram", "BM_FollowerLawHandWritten")
PY
