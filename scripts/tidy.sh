#!/usr/bin/env bash
# clang-tidy with the project's .clang-tidy over engine/ blocks/ sim/ vpl/ studio/ cli/, zero warnings
# allowed. Needs a configured build folder for compile_commands.json (default build/).
#   scripts/tidy.sh [BUILD_DIR] [FILE...]     (files: only those; default: every source)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files 'engine/*.cpp' 'blocks/*.cpp' 'sim/*.cpp' 'vpl/*.cpp' 'studio/*.cpp' 'cli/*.cpp')
fi
log=$(mktemp)
# run-clang-tidy runs the files in parallel and exits non-zero on a crash; warnings are
# counted from its output (WarningsAsErrors stays empty so that every file is reported).
run-clang-tidy -quiet -j "$(nproc)" -p "$build" "${files[@]}" >"$log" 2>&1 || true
warnings=$(grep -cE '^[^ ]+:[0-9]+:[0-9]+: (warning|error):' "$log" || true)
if [ "$warnings" -ne 0 ]; then
  grep -E -A3 '^[^ ]+:[0-9]+:[0-9]+: (warning|error):' "$log" | head -200
  echo "tidy: $warnings warnings in ${#files[@]} files"
  exit 1
fi
echo "tidy: ${#files[@]} files, no warnings"
