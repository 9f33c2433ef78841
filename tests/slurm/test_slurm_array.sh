#!/usr/bin/env bash
# CTest `slurm.array`: a real Slurm job array on the local single-node cluster
# (scripts/slurm/local-cluster.sh). Submits a 4-task array of `ofnav compare` over S2 and S3
# (40 runs, three configurations) plus its merge job (scripts/slurm/submit.sh --wait), runs
# the same command unsharded, and checks that the merged outputs are the unsharded ones:
# runs.csv and the figures byte for byte, summary.json apart from its wall-clock fields
# (docs/cluster.md) and the command line (which names the output folder), table.md apart from
# its timing rows. Fails, with Slurm's own log lines, if the cluster cannot start.
#
# usage: tests/slurm/test_slurm_array.sh OFNAV_BINARY SOURCE_DIR
set -euo pipefail

ofnav=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d /tmp/ofnav-slurm-test.XXXXXX)
chmod 755 "$work"  # munged wants every folder above its socket searchable by all
# Its own state folder and ports, so that a cluster someone started by hand is left alone. The
# folder is fixed: if CTest's timeout killed an earlier run before its cleanup, the daemons it
# left are found by their pid files there and stopped first.
export OFNAV_SLURM_DIR=/tmp/ofnav-slurm-ctest
export OFNAV_SLURM_CTLD_PORT=${OFNAV_SLURM_CTLD_PORT:-16917}
export OFNAV_SLURM_SLURMD_PORT=${OFNAV_SLURM_SLURMD_PORT:-16918}
# shellcheck disable=SC2317  # called by the EXIT trap
cleanup() {
  local status=$?
  "$src/scripts/slurm/local-cluster.sh" stop || status=1
  rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT
"$src/scripts/slurm/local-cluster.sh" stop

conf=$("$src/scripts/slurm/local-cluster.sh" start)
eval "$conf"

# shellcheck disable=SC2054  # the commas are inside --configs
args=(compare --root "$src" --scenarios s2,s3 --runs 40 --seed 1
  --configs improved-astar+ofnav-mpc,improved-astar+rpp,astar+ofmpc)
cd "$work"
t0=$SECONDS
# Timeouts well inside CTest's (1200 s), so that the cleanup runs.
"$src/scripts/slurm/submit.sh" --shards 4 --cpus 1 --time 0:10:00 --out sharded \
  --ofnav "$ofnav" --wait --timeout 600 -- "${args[@]}"
t_sharded=$((SECONDS - t0))
t0=$SECONDS
timeout 300 "$ofnav" "${args[@]}" --out unsharded --quiet > /dev/null
t_unsharded=$((SECONDS - t0))
echo "slurm.array: 4-task array + merge ${t_sharded} s, unsharded ${t_unsharded} s"

a=unsharded
b=sharded/result
status=0
for f in s2/runs.csv s3/runs.csv s2/paths.png s3/paths.png s2/replay.html s3/replay.html; do
  if cmp -s "$a/$f" "$b/$f"; then echo "identical: $f"; else echo "DIFFERS: $f"; status=1; fi
done
/usr/bin/python3 - "$a" "$b" <<'PY' || status=1
import json, re, sys
a, b = sys.argv[1:3]
WALL_CLOCK = {"wall_time_s", "mean_planning_time_s", "mean_controller_time_s", "step_time_us_p50",
              "step_time_us_p99", "step_time_us_max", "mean_replanning_time_s", "command"}
def strip(j):
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if k not in WALL_CLOCK}
    if isinstance(j, list):
        return [strip(v) for v in j]
    return j
ok = True
for f in ["summary.json", "s2/summary.json", "s3/summary.json"]:
    same = strip(json.load(open(f"{a}/{f}"))) == strip(json.load(open(f"{b}/{f}")))
    print(("identical apart from the wall-clock fields: " if same else "DIFFERS: ") + f)
    ok &= same
TIMING_ROWS = re.compile(r"^\| (Planning time|Controller time|Step time)")
for f in ["s2/table.md", "s3/table.md"]:
    rows = [[l for l in open(f"{d}/{f}") if not TIMING_ROWS.match(l)] for d in (a, b)]
    print(("identical apart from the timing rows: " if rows[0] == rows[1] else "DIFFERS: ") + f)
    ok &= rows[0] == rows[1]
sys.exit(0 if ok else 1)
PY
exit $status
