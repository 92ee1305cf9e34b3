#!/usr/bin/env bash
# The main job: check the shipped diagrams and run the main scenario headless.
set -euo pipefail
cd "$(dirname "$0")/.."
build/cli/formica check diagrams/examples/*.diagram.json
build/cli/formica run diagrams/scenarios/wander.scenario.json --out out/wander --quiet
cat out/wander/summary.json
