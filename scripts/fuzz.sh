#!/usr/bin/env bash
# Runs the libFuzzer targets of tests/fuzz, one after another, each for SECONDS (default
# 900), in the fuzz build (clang; every library instrumented for coverage, ASan and UBSan).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]      TARGET: diagram scenario case expr vpl
#
# Each target starts from its seeds (tests/fuzz/prepare.py: the shipped files, the bad
# inputs, tests/data/fuzz/<target>/) and a dictionary of its format, and keeps its corpus in
# build-fuzz/fuzz/<target>/corpus between runs. Its log is build-fuzz/fuzz/<target>.log; a
# crash is written beside it as crash-*, leak-* or timeout-*. At the end a table gives the
# runs, cov and ft at the start and end, the corpus, and where in the run the last new edge
# came (a plateau: no new edge in the last tenth). The exit status is 1 when any target
# found something. Not in CI (docs/reliability.md, "Fuzzing": .ci/run is over 45 minutes);
# the regression files run there as the ctest tests named FuzzReplay (tests/CMakeLists.txt).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-900}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(diagram scenario case expr vpl)
for t in "${targets[@]}"; do
  case "$t" in
    diagram | scenario | case | expr | vpl) ;;
    *) echo "fuzz.sh: no target '$t' (diagram scenario case expr vpl)" >&2; exit 2 ;;
  esac
done
command -v clang++ > /dev/null || { echo "fuzz.sh: needs clang++ (apt-get install clang)" >&2; exit 2; }

build=build-fuzz
if [ ! -f "$build/build.ninja" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
    -DFORMICA_FUZZ=ON -DFORMICA_TESTS=OFF -DFORMICA_BENCH=OFF -DFORMICA_STUDIO_WEB=OFF > /dev/null
fi
cmake --build "$build" --target "${targets[@]/%/_fuzz}"

found=0
summary=()
for t in "${targets[@]}"; do
  name=${t}_fuzz
  work=$build/fuzz/$t
  mkdir -p "$work/corpus"
  rm -rf "$work/seeds"
  python3 tests/fuzz/prepare.py seeds "$name" "$work/seeds"
  python3 tests/fuzz/prepare.py dict "$name" "$work/dict"
  log=$build/fuzz/$t.log
  echo "fuzz.sh: $name for ${seconds} s, log $log"
  # -timeout: one input taking 10 s is a hang; -rss_limit_mb: a bounded memory per input.
  set +e
  "$build/tests/fuzz/$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 \
    -dict="$work/dict" -print_final_stats=1 -artifact_prefix="$build/fuzz/$t-" \
    "$work/corpus" "$work/seeds" > "$log" 2>&1
  rc=$?
  set -e
  [ $rc -eq 0 ] || found=1
  summary+=("$(python3 - "$log" "$rc" "$t" <<'PY'
import re, sys
log, rc, t = sys.argv[1], int(sys.argv[2]), sys.argv[3]
lines = open(log, errors="replace").read().splitlines()
stat = re.compile(r"^#(\d+)\s+(\w+)\s+cov: (\d+) ft: (\d+) corp: (\d+)/(\S+)")
rows = [m for m in map(stat.match, lines) if m]
init = next((m for m in rows if m.group(2) == "INITED"), rows[0] if rows else None)
last = rows[-1] if rows else None
runs = next((int(x.rsplit(":", 1)[1]) for x in lines if x.startswith("stat::number_of_executed_units")), 0)
last_edge, cov = 0, int(init.group(3)) if init else 0
for m in rows:
    if int(m.group(3)) > cov:
        cov, last_edge = int(m.group(3)), int(m.group(1))
plateau = "at %d%% of the runs" % (100 * last_edge // runs) if runs and last_edge else "none after the seeds"
verdict = "no finding" if rc == 0 else "FOUND (exit %d): see the log" % rc
if init and last:
    print("%-9s %10d runs  cov %6s -> %-6s  ft %6s -> %-6s  corpus %s/%s  last new edge %s  %s" % (
        t, runs, init.group(3), last.group(3), init.group(4), last.group(4), last.group(5),
        last.group(6), plateau, verdict))
else:
    print("%-9s no statistics in %s  %s" % (t, log, verdict))
PY
)")
done
printf '%s\n' "${summary[@]}"
exit $found
