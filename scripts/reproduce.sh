#!/usr/bin/env bash
# The main job: installs what is missing, builds, and regenerates the project's results into
# out/:
#   - Fig. 1 (A* vs SDM-A* vs Improved A*) on the bundled office and cluttered maps, with the
#     path-quality metrics as JSON beside each figure;
#   - Table I (A*-OFMPC vs Improved A*-OFMPC, 100 paired runs of scenarios/s1.yaml) in
#     out/table1/ (table.md, summary.json, runs.csv, timings.csv), and the same evaluation of
#     s2 and s3 in out/eval_s2/, out/eval_s3/;
#   - Fig. 2 (both configurations on run 0 of the Table I evaluation) as out/fig2_*.png;
#   - `ofnav reproduce`: Tables I-II and Figs. 1-5 with the shipped Neural-OFMPC model, and
#     out/reproduce/REPORT.md with the paper's numbers beside ofnav's.
# docs/experiments/reproduction.md records what this printed and compares it with the paper.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${OFNAV_JOBS:-2}"
seed="${OFNAV_SEED:-1}"

scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs" --target ofnav

mkdir -p out
fig1() {  # name map start goal
  build/ofnav plan --map "$2" --start "$3" --goal "$4" --planner all --png "out/$1.png"
  build/ofnav plan --map "$2" --start "$3" --goal "$4" --planner all --json > "out/$1.json.tmp"
  mv "out/$1.json.tmp" "out/$1.json"
}
fig1 fig1_office maps/office.yaml 1.5,1.5 28.5,18.5
fig1 fig1_cluttered maps/cluttered.yaml 1.0,1.0 29.0,19.0

configs=astar+ofmpc,improved-astar+ofmpc
echo "== Table I: scenarios/s1.yaml, 100 runs, seed $seed"
build/ofnav eval --scenario scenarios/s1.yaml --runs 100 --seed "$seed" --configs "$configs" \
  --threads "$jobs" --out out/table1
for s in s2 s3; do
  echo "== scenarios/$s.yaml, 100 runs, seed $seed"
  build/ofnav eval --scenario "scenarios/$s.yaml" --runs 100 --seed "$seed" --configs "$configs" \
    --threads "$jobs" --out "out/eval_$s"
done

# Fig. 2: run 0 of the Table I evaluation, for each configuration (exit 1 = not a success,
# which is a result, not an error).
run0=$(awk -F, 'NR == 2 { print $2 }' out/table1/runs.csv)
for c in astar improved-astar; do
  build/ofnav run --scenario scenarios/s1.yaml --seed "$run0" --config "$c+ofmpc" \
    --png "out/fig2_$c.png" --trace "out/fig2_$c.json" || [ $? -eq 1 ]
done
echo "== ofnav reproduce (Tables I-II, Figs. 1-5)"
build/ofnav reproduce --out out/reproduce --runs 100 --seed "$seed" --threads "$jobs" > /dev/null
echo "figures, tables and metrics written to out/ (report: out/reproduce/REPORT.md)"
