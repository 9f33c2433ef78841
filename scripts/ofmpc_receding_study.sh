#!/usr/bin/env bash
# OFMPC's `ignore_receding` option (docs/simulation.md, "Receding obstacles"): every paper
# scenario and its reacting variants, with the option off (the shipped scenario files) and on
# (the same files with `controller: {ofmpc: {ignore_receding: on}}` added), on the same run
# seeds, for A*-OFMPC, Improved A*-OFMPC and Improved A*-Neural-OFMPC (the shipped model).
# Prints one Markdown table. Usage: scripts/ofmpc_receding_study.sh [RUNS] [SEED]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs="${1:-1000}"
seed="${2:-1}"
ofnav="$root/build/ofnav"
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
  # The copy lives elsewhere, so its map path is made absolute.
  sed "s#file: \.\./maps/#file: $root/maps/#" "$src" > "$work/$s.yaml"
  printf '\ncontroller:\n  ofmpc:\n    ignore_receding: on\n' >> "$work/$s.yaml"
  "$ofnav" eval --scenario "$src" --runs "$runs" --seed "$seed" --configs "$configs" \
    --threads 0 --quiet --model "$root/models/neural_ofmpc.ofnn" --out "$work/off_$s" > /dev/null
  "$ofnav" eval --scenario "$work/$s.yaml" --runs "$runs" --seed "$seed" --configs "$configs" \
    --threads 0 --quiet --model "$root/models/neural_ofmpc.ofnn" --out "$work/on_$s" > /dev/null
done
python3 - "$work" "$runs" "$seed" "${scenarios[@]}" <<'EOF'
import json, sys
work, runs, seed, scenarios = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
print(f"{runs} runs of each scenario, seed {seed}: success, collisions (static and dynamic) and "
      "mean steps over the successful runs, ignore_receding off → on")
print()
print("| scenario | configuration | success off → on | collisions off → on | steps off → on |")
print("|---|---|---:|---:|---:|")
for s in scenarios:
    off = json.load(open(f"{work}/off_{s}/summary.json"))["configs"]
    on = json.load(open(f"{work}/on_{s}/summary.json"))["configs"]
    for a, b in zip(off, on):
        assert a["name"] == b["name"]
        print(f"| {s} | {a['name']} | {100 * a['success_rate']:.1f} → {100 * b['success_rate']:.1f} % "
              f"| {100 * a['collision_rate']:.1f} → {100 * b['collision_rate']:.1f} % "
              f"| {a['mean_steps']:.1f} → {b['mean_steps']:.1f} |")
EOF
