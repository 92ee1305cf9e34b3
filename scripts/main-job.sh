#!/usr/bin/env bash
# The main job: the shipped example diagram, checked and run headless.
set -euo pipefail
cd "$(dirname "$0")/.."
build/cli/formica check diagrams/examples/*.diagram.json
build/cli/formica run diagrams/examples/counter.diagram.json --duration 3
