#!/usr/bin/env bash
# Instructions per wave of one benchmark, old binary against new, counted by callgrind inside
# Runtime::step() only (the wave: firing, emits, the queue), so that setup and the benchmark
# loop do not count. Repeatable whatever else the machine is doing, unlike times.
#   bench/instructions.sh OLD_BIN NEW_BIN BENCHMARK_FILTER
set -euo pipefail
old=$1
new=$2
filter=$3
out=$(mktemp -d)
for side in old new; do
  bin=$old
  [ "$side" = new ] && bin=$new
  valgrind --tool=callgrind --callgrind-out-file="$out/$side.out" \
    --toggle-collect='formica::Runtime::step()' "$bin" --benchmark_filter="$filter" \
    --benchmark_min_time=0.05 >/dev/null 2>"$out/$side.err"
done
python3 - "$out" "$filter" <<'PY'
import re, sys
def per_step(path):
    names, calls, cfn, total = {}, 0, None, None
    for line in open(path):
        m = re.match(r'(c?fn)=\((\d+)\)(?: (.*))?', line)
        if m:
            kind, ident, name = m.groups()
            if name:
                names[ident] = name
            if kind == 'cfn':
                cfn = names.get(ident)
            continue
        m = re.match(r'calls=(\d+)', line)
        if m and cfn and cfn.startswith('formica::Runtime::step()'):
            calls += int(m.group(1))
        m = re.match(r'(?:summary|totals): (\d+)', line)
        if m:
            total = int(m.group(1))
    return total / calls, calls
o, oc = per_step(f"{sys.argv[1]}/old.out")
n, nc = per_step(f"{sys.argv[1]}/new.out")
print(f"{sys.argv[2]}: instructions per wave old {o:.0f} ({oc} waves), new {n:.0f} ({nc} waves), new/old {n / o:.3f}")
PY
