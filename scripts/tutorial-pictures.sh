#!/bin/sh
# Writes the pictures of the tutorials (docs/tutorials.md), never drawn by hand. In each
# step's folder diagrams/tutorials/NN-name/:
#   X.diagram.json  -> X.diagram.dot and X.diagram.svg  (formica graph, left to right),
#                      also for a diagram outside the folder that the scenario names
#                      (named after its path: paper-literal-follower.diagram.svg)
#   Y.scenario.json -> Y.trajectory.svg                 (the trajectory.svg of formica run)
# Run it from the repository root after changing a step; with folders, only those steps:
#   scripts/tutorial-pictures.sh [diagrams/tutorials/NN-name ...]
# FORMICA names the program (default build/cli/formica). The test
# TutorialStep.PicturesAreWhatTheScriptWrites fails when a committed picture is stale.
set -eu
formica=${FORMICA:-build/cli/formica}
[ -x "$formica" ] || { echo "tutorial-pictures: no $formica (build it, or set FORMICA)" >&2; exit 2; }
[ $# -gt 0 ] || set -- diagrams/tutorials/[0-9][0-9]-*
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for step in "$@"; do
  step=${step%/}
  # Its own diagrams, and the shipped ones its scenario names (two folders up),
  # whose pictures go into the step's folder under their file's name.
  named=$(sed -n 's/.*"diagram": "\([^"]*\)".*/\1/p' "$step"/*.scenario.json | grep / | sort -u || true)
  for diagram in "$step"/*.diagram.json $(for d in $named; do echo "$step/$d"; done); do
    [ -e "$diagram" ] || continue
    # Named after the path from the step's folder, "../" left out and folders joined by
    # '-': the paper's literal follower gives paper-literal-follower.diagram.
    name=${diagram#"$step"/}
    while [ "${name#../}" != "$name" ]; do name=${name#../}; done
    name=$(printf '%s' "$name" | tr / -)
    stem=$step/${name%.json}
    "$formica" graph "$diagram" --format dot --out "$stem.dot"
    "$formica" graph "$diagram" --format svg --out "$stem.svg"
    echo "wrote $stem.dot $stem.svg"
  done
  for scenario in "$step"/*.scenario.json; do
    [ -e "$scenario" ] || continue
    "$formica" run "$scenario" --out "$scratch/run" --quiet --no-report
    cp "$scratch/run/trajectory.svg" "${scenario%.scenario.json}.trajectory.svg"
    rm -rf "$scratch/run"
    echo "wrote ${scenario%.scenario.json}.trajectory.svg"
  done
done
