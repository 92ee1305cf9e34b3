#!/usr/bin/env bash
# The main job: check the shipped diagrams and run the paper's formation scenario headless.
set -euo pipefail
cd "$(dirname "$0")/.."
build/cli/formica check diagrams/*.diagram.json diagrams/parts/*.diagram.json diagrams/examples/*.diagram.json
build/cli/formica run diagrams/scenarios/paper.scenario.json --out out/paper --quiet
cat out/paper/summary.json
