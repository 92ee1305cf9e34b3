#!/usr/bin/env bash
# Counts positional port and parameter reads in blocks/ (issue 9: there must be none; fire
# and setup code use named handles). With a git revision, counts in that revision instead.
#   scripts/count-positional.sh [REV]
# Prints each hit and the total; exits 1 when there is any.
set -euo pipefail
cd "$(dirname "$0")/.."
accessors='num|in|has|emit|emit_number|num_param|param|connected|field|layout_of|param_error|param_loc|param_given|input_type|set_input_type|set_output_type|input|output|state_at'
pattern="\\b(${accessors})\\((\\s*[a-z]\\s*,)?\\s*[0-9]+\\s*[,)]"
if [ $# -gt 0 ]; then
  hits=$(git grep -nE "$pattern" "$1" -- 'blocks/*.cpp' 'blocks/*.h' || true)
else
  hits=$(grep -nE "$pattern" blocks/*.cpp blocks/*.h || true)
fi
count=$(printf '%s' "$hits" | grep -c . || true)
[ -n "$hits" ] && printf '%s\n' "$hits"
echo "positional indices in blocks/: $count"
[ "$count" -eq 0 ]
