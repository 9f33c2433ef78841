#!/usr/bin/env bash
# Regenerates every result a refactoring must keep bit-identical, into OUT:
#   - `ofnav reproduce` (Tables I-II, Figs. 1-5, on the shipped model);
#   - `ofnav compare --runs RUNS` on S1-S3 (the paper's controllers and the peers, the same episodes);
#   - `ofnav eval --runs RUNS` with the default configurations of every shipped scenario;
#   - optionally (TRAIN=1) `ofnav train --seed 1` with configs/train.yaml and train_escape.yaml.
# Then `scripts/results-fingerprint.sh --compare A B` checks two such folders with cmp: every
# runs.csv (reproduce's table*_runs.csv included), every figure, the trained model's .pt and learning curve. Wall-clock timings
# (timings.csv, the tables' timing rows, summary.json) are not results and are not compared.
# Usage: scripts/results-fingerprint.sh OUT [RUNS]        (from a built checkout: build/ofnav)
#        scripts/results-fingerprint.sh --compare A B
set -euo pipefail

if [ "${1:-}" = "--compare" ]; then
  a="$2"; b="$3"; status=0; count=0
  while IFS= read -r f; do
    count=$((count + 1))
    if [ ! -f "$b/$f" ]; then echo "missing in $b: $f"; status=1; continue; fi
    cmp -s "$a/$f" "$b/$f" || { echo "differs: $f"; status=1; }
  done < <(cd "$a" && find . -type f \( -name '*runs.csv' -o -name '*.png' -o -name '*.pt' \
             -o -name learning_curve.csv \) | sort)
  echo "compared $count files: $([ $status -eq 0 ] && echo identical || echo DIFFERENT)"
  exit $status
fi

out="$1"; runs="${2:-100}"
cd "$(dirname "$0")/.."
ofnav="${OFNAV:-build/ofnav}"   # OFNAV=/path/to/ofnav runs another build on this checkout
rm -rf "$out"; mkdir -p "$out/eval"
"$ofnav" reproduce --out "$out/reproduce" --runs "$runs" --seed 1 >/dev/null
# The six configurations compared before the oracle joined the default list, so that folders
# written before and after it stay comparable.
"$ofnav" compare --scenarios s1,s2,s3 --runs "$runs" --seed 1 --out "$out/compare" --quiet \
  --configs improved-astar+ofmpc,improved-astar+neural-ofmpc,improved-astar+dwa,improved-astar+rpp,improved-astar+mppi,astar+ofmpc \
  >/dev/null
for s in scenarios/*.yaml; do
  n=$(basename "$s" .yaml)
  # The paper's Table I pair, the default list before ofnav-mpc led it.
  "$ofnav" eval --scenario "$s" --runs "$runs" --seed 1 --out "$out/eval/$n" \
    --configs astar+ofmpc,improved-astar+ofmpc >/dev/null
done
if [ "${TRAIN:-0}" = 1 ]; then
  "$ofnav" train --config configs/train.yaml --seed 1 --out "$out/train" >/dev/null
  "$ofnav" train --config configs/train_escape.yaml --seed 1 --out "$out/train_escape" >/dev/null
fi
echo "results-fingerprint: wrote $out"
