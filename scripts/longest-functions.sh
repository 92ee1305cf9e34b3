#!/usr/bin/env bash
# Lists the longest functions of engine/ blocks/ sim/ vpl/ cli/ (their lines, file and name, as
# universal-ctags finds their start and end), and fails when one is over the limit.
#
#   scripts/longest-functions.sh          # top 20; exit 1 if any function is over 150 lines
#   scripts/longest-functions.sh -n 50    # top 50
#   LIMIT=120 scripts/longest-functions.sh
#
# A lambda is counted as part of the function it is written in. The allow-list names the
# functions that may be longer: each is one loop whose length is its instruction set.
set -euo pipefail
cd "$(dirname "$0")/.."

top=20
[ "${1:-}" = "-n" ] && top="${2:?-n needs a count}"
limit="${LIMIT:-150}"
# file:function pairs exempt from the limit.
allow=(
  "engine/expr/expr_eval.cpp:expr::Program::run"  # the expression bytecode loop: one case per instruction
)

if ! ctags --version 2>/dev/null | grep -q "Universal Ctags"; then
  echo "longest-functions: needs universal-ctags (scripts/install-deps.sh installs it)" >&2
  exit 2
fi

# One line per function: "<lines> <file> <scope::name>".
list=$(ctags -R --languages=C++ --kinds-C++=f --fields=+ne -o - \
  engine blocks sim vpl cli |
  awk -F'\t' '
    {
      start = 0; end = 0; scope = ""
      for (i = 4; i <= NF; ++i) {
        if ($i ~ /^line:/) start = substr($i, 6)
        else if ($i ~ /^end:/) end = substr($i, 5)
        else if ($i ~ /^(class|struct|union):/) { scope = $i; sub(/^[a-z]+:/, "", scope) }
      }
      if (start == 0 || end == 0 || $1 ~ /^__anon/) next  # a lambda counts in its function
      gsub(/(^|::)__anon[0-9a-f]+/, "", scope)  # an anonymous namespace
      sub(/^::/, "", scope)
      sub(/^formica(::sim)?(::|$)/, "", scope)
      name = scope == "" ? $1 : scope "::" $1
      print end - start + 1, $2, name
    }' | sort -k1,1nr -k2,2 -k3,3)

printf '%6s  %-34s %s\n' lines file function
head -n "$top" <<<"$list" | awk '{ printf "%6d  %-34s %s\n", $1, $2, $3 }'

over=0
while read -r lines file name; do
  [ "$lines" -gt "$limit" ] || break
  allowed=0
  for a in "${allow[@]}"; do
    [ "$a" = "$file:$name" ] && allowed=1
  done
  if [ "$allowed" -eq 1 ]; then
    echo "allowed: $file $name ($lines lines)"
  else
    echo "too long: $file $name ($lines lines, the limit is $limit)"
    over=1
  fi
done <<<"$list"
exit "$over"
