#!/usr/bin/env bash
# Old binary against new, in the same run: the two benchmark programs alternate, one
# repetition each, ROUNDS times (default 9), so that both see the same noise; prints the
# median CPU time of each benchmark in each binary and their ratio (new / old).
#   bench/compare.sh OLD_BIN NEW_BIN [FILTER]
# e.g. bench/compare.sh /tmp/old/build/bench/blocks_bench build/bench/blocks_bench 'FireHeavy|FollowerLaw'
set -euo pipefail
old=$1
new=$2
filter=${3:-.}
rounds=${ROUNDS:-9}
out=$(mktemp -d)
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
for i in $(seq "$rounds"); do
  for side in old new; do
    bin=$old
    [ "$side" = new ] && bin=$new
    "$bin" --benchmark_filter="$filter" --benchmark_format=json --benchmark_min_time=0.2 \
      > "$out/$side-$i.json" 2>/dev/null
  done
done
python3 - "$out" "$rounds" <<'PY'
import json, sys, statistics
out, rounds = sys.argv[1], int(sys.argv[2])
times = {}
for side in ("old", "new"):
    for i in range(1, rounds + 1):
        for b in json.load(open(f"{out}/{side}-{i}.json"))["benchmarks"]:
            if b.get("error_occurred"):
                sys.exit(f"{side}: {b['name']}: {b.get('error_message')}")
            times.setdefault(b["name"], {}).setdefault(side, []).append(b["cpu_time"])
print(f"{'benchmark':32s} {'old median':>12s} {'new median':>12s} {'new/old':>8s}  spread old, new (min-max)")
for name, t in times.items():
    if "old" not in t or "new" not in t:
        continue
    o, n = statistics.median(t["old"]), statistics.median(t["new"])
    print(f"{name:32s} {o:10.1f}ns {n:10.1f}ns {n / o:8.3f}  "
          f"{min(t['old']):.1f}-{max(t['old']):.1f}, {min(t['new']):.1f}-{max(t['new']):.1f}")
PY
