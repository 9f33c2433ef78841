#!/bin/bash
# Writes the shipped BARN-style set, scenarios/barn/world_NN.yaml (robot radius 0.12 m) and
# scenarios/barn/r025/world_NN.yaml (the same worlds at 0.25 m), from a fixed schedule chosen
# before any evaluation (docs/maps.md#barn-style-worlds): world k = 0..49 has seed k + 1,
# fill_fraction 0.20 + 0.12 k / 49 (after smoothing 9-36 % of the field holds cylinders) and
# smoothing_iterations 2 + k mod 3. Every world has a start-goal path for a 0.25 m robot.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p scenarios/barn/r025
for k in $(seq 0 49); do
  name=$(printf 'world_%02d' "$k")
  fill=$(awk -v k="$k" 'BEGIN { printf "%.4f", 0.20 + 0.12 * k / 49 }')
  smooth=$((2 + k % 3))
  cat > "scenarios/barn/$name.yaml" <<YAML
# BARN-style world $k of 50 (scripts/make-barn-set.sh; docs/scenarios.md#barn-style-worlds).
name: barn_$name
description: BARN-style world $k, fill $fill, smoothing $smooth; no moving obstacles.
map:
  generator: {kind: barn, seed: $((k + 1)), resolution: 0.05, fill_fraction: $fill, smoothing_iterations: $smooth, path_radius_m: 0.25}
start_goal: {mode: fixed, start: [2.25, 1.0, 90], goal: [2.25, 11.0]}
goal_tolerance_m: 1.0   # BARN's success radius
max_steps: 2000         # 100 s at 20 Hz
YAML
  cat > "scenarios/barn/r025/$name.yaml" <<YAML
# BARN-style world $k at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../$name.yaml
name: barn_r025_$name
robot: {radius_m: 0.25}
YAML
done
echo "make-barn-set: wrote 50 worlds to scenarios/barn/ and scenarios/barn/r025/"
