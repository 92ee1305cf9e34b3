#!/usr/bin/env bash
# Installs the Debian packages Formica needs, only those missing. Idempotent.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git universal-ctags
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libode-dev libeigen3-dev libcli11-dev libpugixml-dev zlib1g-dev
  clang-format clang-tidy graphviz python3-jsonschema
  libcpp-httplib-dev chromium
)
# Node and npm build the studio's web application. Where a node is already there (ours come
# with npm of their own), Debian's npm package would conflict with it: only a machine with
# neither gets Debian's nodejs and npm.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  packages+=(nodejs npm)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
