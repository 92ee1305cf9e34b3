#!/usr/bin/env bash
# Builds the Formica Studio web app (studio/web/) into OUT_DIR (default studio/web/dist):
#   scripts/build-studio.sh [OUT_DIR]
# Runs `npm ci` only when node_modules is missing or older than package-lock.json, then
# `vite build`. Needs Node >= 18 and npm (Debian's nodejs provides npm, or the npm package).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
web="$root/studio/web"
out="${1:-$web/dist}"
case "$out" in /*) ;; *) out="$PWD/$out" ;; esac

missing=()
command -v node >/dev/null 2>&1 || missing+=(node)
command -v npm >/dev/null 2>&1 || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "build-studio.sh: ${missing[*]} not found: the studio's web app needs Node.js >= 18 and npm." >&2
  echo "  install them with: apt-get install -y nodejs npm   (or run scripts/install-deps.sh)" >&2
  exit 2
fi
major="$(node -p 'process.versions.node.split(".")[0]')"
if [ "$major" -lt 18 ]; then
  echo "build-studio.sh: node $(node --version) is too old: Vite 5 needs Node.js >= 18." >&2
  exit 2
fi

cd "$web"
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules ]; then
  echo "build-studio.sh: npm ci (node_modules missing or older than package-lock.json)"
  npm ci --no-audit --no-fund
  touch node_modules
fi
npx --no-install vite build --outDir "$out" --emptyOutDir --logLevel warn
echo "build-studio.sh: built $out"
