#!/bin/bash
# Runs configurations on the 50 shipped BARN-style worlds (scenarios/barn/, one run each, no
# moving obstacles) at robot radius 0.12 m and 0.25 m (scenarios/barn/r025/), and prints one
# Markdown table per radius: successes, timeouts, collisions and the mean time to goal.
# usage: scripts/barn-eval.sh OUT_DIR [CONFIGS] [OFNAV]
#   CONFIGS: a comma-separated PLANNER+CONTROLLER list (default: every controller and the oracle)
#   OFNAV:   the binary (default build/ofnav)
# OUT_DIR/r012/world_NN and OUT_DIR/r025/world_NN hold each world's `ofnav eval` outputs.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/barn-eval.sh OUT_DIR [CONFIGS] [OFNAV]}
configs=${2:-improved-astar+ofnav-mpc,improved-astar+ofmpc,improved-astar+neural-ofmpc,improved-astar+rpp,improved-astar+mppi,improved-astar+dwa,astar+ofmpc,improved-astar+oracle}
ofnav=${3:-build/ofnav}
jobs=$(nproc 2>/dev/null || echo 2)
for set in r012 r025; do
  dir=scenarios/barn
  [ "$set" = r025 ] && dir=scenarios/barn/r025
  mkdir -p "$out/$set"
  ls "$dir"/world_*.yaml | xargs -P "$jobs" -I{} sh -c \
    'n=$(basename {} .yaml); "$0" eval --scenario {} --runs 1 --seed 1 --threads 1 --quiet --configs "$1" --out "$2/$n" > "$2/$n.log" 2>&1 || { cat "$2/$n.log" >&2; exit 255; }' \
    "$ofnav" "$configs" "$out/$set"
done
for set in r012 r025; do
  radius=0.12
  [ "$set" = r025 ] && radius=0.25
  echo
  echo "robot radius $radius m, 50 worlds, one run each:"
  echo
  echo "| configuration | success | timeout | static collision | other | mean time to goal [s] |"
  echo "|---|---:|---:|---:|---:|---:|"
  cat "$out/$set"/world_*/runs.csv | awk -F, '
    $1 == "run" { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    {
      c = $col["config"]; o = $col["outcome"]
      if (!(c in n)) order[++k] = c
      n[c]++
      if (o == "success") { s[c]++; t[c] += $col["sim_time_s"] }
      else if (o == "timeout") to[c]++
      else if (o == "collision_static") cs[c]++
      else other[c]++
    }
    END {
      for (i = 1; i <= k; ++i) {
        c = order[i]
        printf "| %s | %d | %d | %d | %d | %s |\n", c, s[c], to[c], cs[c], other[c],
               s[c] ? sprintf("%.1f", t[c] / s[c]) : "–"
      }
    }'
done
