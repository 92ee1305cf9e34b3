#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build, and run the main job.
set -euo pipefail
cd "$(dirname "$0")"
scripts/install-deps.sh
scripts/build.sh build
scripts/main-job.sh
