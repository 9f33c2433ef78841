#!/bin/bash
# Runs configurations on the 50 shipped BARN-style worlds (scenarios/barn/, one run each, no
# moving obstacles) at robot radius 0.12 m and 0.25 m (scenarios/barn/r025/) with
# `ofnav compare --barn-score`, and prints one short Markdown table per radius from the two
# pooled summaries: successes, timeouts, collisions, the mean time to goal and the mean BARN
# score, success * T_opt / clip(T, 2 T_opt, 8 T_opt) (Perille et al. 2020).
# usage: scripts/barn-eval.sh OUT_DIR [CONFIGS] [OFNAV]
#   CONFIGS: a comma-separated PLANNER+CONTROLLER list (default: `ofnav compare`'s, every
#            controller and the oracle)
#   OFNAV:   the binary (default build/ofnav)
# OUT_DIR is the compare's output: COMPARE.md, sets/barn/ and sets/barn_r025/ (the pooled
# tables), and a folder per world.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/barn-eval.sh OUT_DIR [CONFIGS] [OFNAV]}
configs=${2:-}
ofnav=${3:-build/ofnav}
"$ofnav" compare --scenarios barn,barn/r025 --barn-score --runs 1 --seed 1 \
  ${configs:+--configs "$configs"} --out "$out" --quiet > /dev/null
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
for folder, radius in (("barn", "0.12"), ("barn_r025", "0.25")):
    s = json.load(open(f"{out}/sets/{folder}/summary.json"))
    n = s["runs"]
    print(f"\nrobot radius {radius} m, {n} worlds, one run each:\n")
    print("| configuration | success | timeout | static collision | other | "
          "mean time to goal [s] | mean BARN score |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for c in s["configs"]:
        ok = c["successes"]
        timeout = round(c["timeout_rate"] * n)
        static = round(c["collision_static_rate"] * n)
        t = c["mean_time_to_goal_s"]
        score = c["mean_barn_score"]
        print(f"| {c['name']} | {ok} | {timeout} | {static} | {n - ok - timeout - static} | "
              f"{'–' if t is None else f'{t:.1f}'} | "
              f"{'–' if score is None else f'{score:.3f}'} |")
PY
