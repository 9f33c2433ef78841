#!/usr/bin/env bash
# The main job: installs what is missing, builds, and regenerates the project's results into
# out/. Today that is the paper's Fig. 1 (A* vs SDM-A* vs Improved A*) on the bundled office and
# cluttered maps, with the path-quality metrics as JSON beside each figure. Later issues extend
# this script to the full paper reproduction (Tables I-II, Figs. 2-5).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${OFNAV_JOBS:-2}"

scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs" --target ofnav

mkdir -p out
run() {  # name map start goal
  build/ofnav plan --map "$2" --start "$3" --goal "$4" --planner all --png "out/$1.png"
  build/ofnav plan --map "$2" --start "$3" --goal "$4" --planner all --json > "out/$1.json.tmp"
  mv "out/$1.json.tmp" "out/$1.json"
}
run fig1_office maps/office.yaml 1.5,1.5 28.5,18.5
run fig1_cluttered maps/cluttered.yaml 1.0,1.0 29.0,19.0
echo "figures and metrics written to out/"
