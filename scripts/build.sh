#!/usr/bin/env bash
# Configures and builds. Idempotent.
#
#   scripts/build.sh [DIR [BUILD_TYPE] [CMAKE_FLAG...]]
#
# DIR defaults to build/, BUILD_TYPE to RelWithDebInfo (Debug, Release, ...: any word that
# does not start with '-'); the flags after them go to cmake as they are.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build}
shift || true
type=RelWithDebInfo
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then
  type=$1
  shift
fi
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE="$type" "$@" >/dev/null
cmake --build "$dir" -j "$(nproc)"
