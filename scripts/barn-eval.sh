#!/bin/bash
# Runs configurations on the 50 shipped BARN-style worlds (scenarios/barn/, one run each, no
# moving obstacles) at robot radius 0.12 m and 0.25 m (scenarios/barn/r025/), and prints one
# Markdown table per radius: successes, timeouts, collisions, the mean time to goal and the mean
# BARN score, success * T_opt / clip(T, 2 T_opt, 8 T_opt) (Perille et al. 2020), with T_opt the
# world's Theta* path length at the robot radius over v_max (1 m/s).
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
# T_opt: each world's map (the scenario's generator line) planned with Theta* at the radius.
mkdir -p "$out/maps"
topt() {  # topt WORLD_YAML RADIUS
  local gen seed fill smooth map
  gen=$(grep 'generator:' "$1")
  seed=$(sed -E 's/.*seed: ([0-9]+).*/\1/' <<< "$gen")
  fill=$(sed -E 's/.*fill_fraction: ([0-9.]+).*/\1/' <<< "$gen")
  smooth=$(sed -E 's/.*smoothing_iterations: ([0-9]+).*/\1/' <<< "$gen")
  map="$out/maps/$(basename "$1" .yaml).yaml"
  [ -f "$map" ] || "$ofnav" map generate --kind barn --seed "$seed" --fill-fraction "$fill" \
    --smoothing-iterations "$smooth" --out "$map" > /dev/null
  "$ofnav" plan --map "$map" --start 2.25,1 --goal 2.25,11 --planner theta-star \
    --robot-radius "$2" --json | sed -nE 's/.*"length_m": ([0-9.eE+-]+).*/\1/p' | head -1
}
for set in r012 r025; do
  radius=0.12
  [ "$set" = r025 ] && radius=0.25
  echo
  echo "robot radius $radius m, 50 worlds, one run each:"
  echo
  echo "| configuration | success | timeout | static collision | other | mean time to goal [s] | mean BARN score |"
  echo "|---|---:|---:|---:|---:|---:|---:|"
  for f in scenarios/barn/world_*.yaml; do
    n=$(basename "$f" .yaml)
    t_opt=$(topt "$f" "$radius")
    awk -F, -v t_opt="$t_opt" 'NR == 1 { print $0 ",t_opt_s"; next } { print $0 "," t_opt }' \
      "$out/$set/$n/runs.csv" | { [ "$n" = world_00 ] && cat || tail -n +2; }
  done | awk -F, '
    NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    {
      c = $col["config"]; o = $col["outcome"]; topt = $col["t_opt_s"]
      if (!(c in n)) order[++k] = c
      n[c]++
      if (o == "success") {
        s[c]++; t[c] += $col["sim_time_s"]
        T = $col["sim_time_s"]; if (T < 2 * topt) T = 2 * topt; if (T > 8 * topt) T = 8 * topt
        score[c] += topt / T
      }
      else if (o == "timeout") to[c]++
      else if (o == "collision_static") cs[c]++
      else other[c]++
    }
    END {
      for (i = 1; i <= k; ++i) {
        c = order[i]
        printf "| %s | %d | %d | %d | %d | %s | %.3f |\n", c, s[c], to[c], cs[c], other[c],
               s[c] ? sprintf("%.1f", t[c] / s[c]) : "–", score[c] / n[c]
      }
    }'
done
