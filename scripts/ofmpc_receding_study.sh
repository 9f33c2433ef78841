#!/usr/bin/env bash
# OFMPC's `ignore_receding` option (docs/experiments/receding_and_recovery.md, "Receding
# obstacles"): every paper scenario and its reacting variants, with the option off (the shipped
# scenario files) and on (the same files with `controller: {ofmpc: {ignore_receding: on}}`
# added), on the same run seeds, for A*-OFMPC, Improved A*-OFMPC and Improved A*-Neural-OFMPC
# (the shipped model unless MODEL is given).
# Prints one Markdown table. Usage: scripts/ofmpc_receding_study.sh [RUNS] [SEED] [MODEL]
# (MODEL: the Neural-OFMPC model file, models/neural_ofmpc.ofnn by default).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs="${1:-1000}"
seed="${2:-1}"
model="$(realpath "${3:-$root/models/neural_ofmpc.ofnn}")"
ofnav="${OFNAV:-$root/build/ofnav}"  # OFNAV: another build of the CLI
[[ -x "$ofnav" ]] || { echo "ofmpc_receding_study: build first ($ofnav not found)" >&2; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
configs=astar+ofmpc,improved-astar+ofmpc,improved-astar+neural-ofmpc
scenarios=(s1 s2 s3 s1_reflect s2_reflect s3_reflect s1_yield s2_yield s3_yield)
for s in "${scenarios[@]}"; do
  src="$root/scenarios/$s.yaml"
  if grep -q '^controller:' "$src"; then
    echo "ofmpc_receding_study: $src already has a controller block" >&2
    exit 1
  fi
  # The copy lives elsewhere, so a map path relative to scenarios/ is made absolute.
  python3 - "$src" "$work/$s.yaml" "$root" <<'EOF'
import sys
src, dst, root = sys.argv[1:]
text = open(src).read().replace("file: ../maps/", "file: " + root + "/maps/")
if "file: ../" in text or "file: ./" in text:
    sys.exit(f"ofmpc_receding_study: {src} has a relative path this script does not rewrite")
open(dst, "w").write(text.rstrip("\n") + "\n\ncontroller:\n  ofmpc:\n    ignore_receding: on\n")
EOF
  "$ofnav" eval --scenario "$src" --runs "$runs" --seed "$seed" --configs "$configs" \
    --threads 0 --quiet --model "$model" --out "$work/off_$s" > /dev/null
  "$ofnav" eval --scenario "$work/$s.yaml" --runs "$runs" --seed "$seed" --configs "$configs" \
    --threads 0 --quiet --model "$model" --out "$work/on_$s" > /dev/null
done
python3 - "$work" "$runs" "$seed" "${scenarios[@]}" <<'EOF'
import json, sys
work, runs, seed, scenarios = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
print(f"{runs} runs of each scenario, seed {seed}, ignore_receding off → on: success, collisions "
      "(static and dynamic), timeouts, and mean steps over each side's successful runs (not paired)")
print()
print("| scenario | configuration | success | collisions | timeouts | steps |")
print("|---|---|---:|---:|---:|---:|")
for s in scenarios:
    off = json.load(open(f"{work}/off_{s}/summary.json"))["configs"]
    on = json.load(open(f"{work}/on_{s}/summary.json"))["configs"]
    assert [c["name"] for c in off] == [c["name"] for c in on], s
    steps = lambda c: "–" if c["mean_steps"] is None else f"{c['mean_steps']:.1f}"
    for a, b in zip(off, on):
        print(f"| {s} | {a['name']} | {100 * a['success_rate']:.1f} → {100 * b['success_rate']:.1f} % "
              f"| {100 * a['collision_rate']:.1f} → {100 * b['collision_rate']:.1f} % "
              f"| {100 * a['timeout_rate']:.1f} → {100 * b['timeout_rate']:.1f} % "
              f"| {steps(a)} → {steps(b)} |")
EOF
