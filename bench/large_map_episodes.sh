#!/usr/bin/env bash
# What one episode costs on a site-sized map against S3, and where the time goes
# (docs/experiments/benchmarks.md, "Large maps"). For each scenario and each ofnav binary:
#   - `ofnav eval --runs 1` and `--runs RUNS` (one thread): the harness's wall time, so the
#     cost of each extra episode is (wall(RUNS) - wall(1)) / (RUNS - 1), and the peak memory
#     (GNU time's maximum resident set) of both, which must not grow with the runs;
#   - from timings.csv (builds that write run_time_s): the mean wall time of a run, its planning
#     and control, and the rest in two parts: the set-up before the episode starts (drawing the
#     instance, building the controller; the planner on a thread's first run) and the
#     simulation (stepping the obstacles, the collision checks and metrics);
#   - `--threads 2`: runs.csv must be byte-identical to one thread's; its peak memory.
# Usage: bench/large_map_episodes.sh [RUNS] [OFNAV...]   (default 100, build/ofnav)
# Each binary runs on this checkout's scenarios; name an older build to compare before/after.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-100}"
shift || true
binaries=("$@")
[ ${#binaries[@]} -gt 0 ] || binaries=(build/ofnav)
configs="${CONFIGS:-improved-astar+rpp}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

summary() {  # summary.json -> "wall mean_planning mean_controller"
  /usr/bin/python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
c = s["configs"][0]
print(s["wall_time_s"], c["mean_planning_time_s"], c["mean_controller_time_s"])' "$1"
}

overhead() {  # timings.csv -> "run_ms plan_ms ctrl_ms setup_% sim_%", or dashes
  /usr/bin/python3 -c '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
if not rows or "run_time_s" not in rows[0]:
    print("- - - - -"); sys.exit()
total = lambda k: sum(float(r[k]) for r in rows)
run, setup = total("run_time_s"), total("setup_time_s")
plan, ctrl = total("planning_time_s"), total("controller_time_s")
n = len(rows)
print(f"{1e3*run/n:.3f} {1e3*plan/n:.3f} {1e3*ctrl/n:.3f} {100*setup/run:.1f} "
      f"{100*(run-setup-plan-ctrl)/run:.1f}")' "$1"
}

printf '%-16s %-24s %8s %8s %10s %8s %8s %8s %7s %7s %7s %7s %8s %s\n' scenario binary \
  "wall_1_s" "wall_N_s" "episode_ms" "run_ms" "plan_ms" "ctrl_ms" "setup_%" "sim_%" "rss1_MB" \
  "rssN_MB" "rss2t_MB" "2-thread runs.csv"
for scenario in scenarios/s3.yaml scenarios/large/site_warehouse.yaml \
  scenarios/large/rooms_100m.yaml; do
  name="$(basename "$scenario" .yaml)"
  for bin in "${binaries[@]}"; do
    tag="$(echo "$bin" | tr '/' '_')"
    one="$out/$name-$tag-1" many="$out/$name-$tag-N" two="$out/$name-$tag-2t"
    peak() {  # peak resident memory [kB] of one `ofnav eval` (GNU time's %M)
      /usr/bin/time -f '%M' -o "$out/rss" "$bin" eval --scenario "$scenario" --configs "$configs" \
        --quiet "$@" >/dev/null 2>&1
      cat "$out/rss"
    }
    rss1=$(peak --runs 1 --threads 1 --out "$one")
    rssn=$(peak --runs "$runs" --threads 1 --out "$many")
    rss2=$(peak --runs "$runs" --threads 2 --out "$two")
    read -r w1 _ _ < <(summary "$one/summary.json")
    read -r wn _ _ < <(summary "$many/summary.json")
    read -r run_ms plan_ms ctrl_ms setup sim < <(overhead "$many/timings.csv")
    episode=$(/usr/bin/python3 -c "print(f'{1e3*($wn-$w1)/($runs-1):.2f}')")
    same=$(cmp -s "$many/runs.csv" "$two/runs.csv" && echo identical || echo DIFFERENT)
    printf '%-16s %-24s %8.3f %8.3f %10s %8s %8s %8s %7s %7s %7d %7d %8d %s\n' "$name" "$bin" \
      "$w1" "$wn" "$episode" "$run_ms" "$plan_ms" "$ctrl_ms" "$setup" "$sim" $((rss1 / 1024)) \
      $((rssn / 1024)) $((rss2 / 1024)) "$same"
  done
done
