#!/usr/bin/env bash
# Cluster throughput (docs/experiments/benchmarks.md#sharded-studies-on-slurm), in one run on
# this machine:
#   1. the wall time of `ofnav compare` over S2 and S3, unsharded, against the same study as a
#      4-task Slurm job array plus its merge on the local single-node cluster
#      (scripts/slurm/local-cluster.sh; run as root);
#   2. each configuration's cost per run (`ofnav eval --threads 1`, S2 and S3), from which it
#      projects the wall time of a 10,000-run, 6-configuration study on N nodes.
# Prints a Markdown report on stdout.
#
# usage: bench/cluster_throughput.sh [RUNS] [COST_RUNS]   (defaults 100 and 20; build/ofnav)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
runs=${1:-100}
cost_runs=${2:-20}
ofnav=$root/build/ofnav
configs=improved-astar+ofmpc,improved-astar+neural-ofmpc,improved-astar+dwa,improved-astar+rpp,improved-astar+mppi,astar+ofmpc
work=$(mktemp -d /tmp/ofnav-throughput.XXXXXX)
chmod 755 "$work"
export OFNAV_SLURM_DIR=$work/cluster OFNAV_SLURM_CTLD_PORT=16927 OFNAV_SLURM_SLURMD_PORT=16928
cleanup() { scripts/slurm/local-cluster.sh stop >&2 || true; rm -rf "$work"; }
trap cleanup EXIT
conf=$(scripts/slurm/local-cluster.sh start)
eval "$conf"

# shellcheck disable=SC2054  # the commas are inside --scenarios
args=(compare --root "$root" --scenarios s2,s3 --runs "$runs" --seed 1 --configs "$configs")
ms() { echo $(($(date +%s%N) / 1000000)); }
t0=$(ms)
"$ofnav" "${args[@]}" --out "$work/unsharded" --quiet > /dev/null 2>&1
t_unsharded=$(($(ms) - t0))
t0=$(ms)
scripts/slurm/submit.sh --shards 4 --cpus 1 --out "$work/sharded" --ofnav "$ofnav" --wait \
  -- "${args[@]}" > /dev/null 2>&1
t_sharded=$(($(ms) - t0))
for s in s2 s3; do
  if ! cmp -s "$work/unsharded/$s/runs.csv" "$work/sharded/result/$s/runs.csv"; then
    echo "cluster_throughput: the merged $s/runs.csv differs from the unsharded one" >&2
    exit 1
  fi
done

for c in ${configs//,/ }; do
  for s in s2 s3; do
    "$ofnav" eval --scenario "scenarios/$s.yaml" --runs "$cost_runs" --seed 1 --configs "$c" \
      --threads 1 --out "$work/cost/$c/$s" --quiet > /dev/null 2>&1
  done
done

/usr/bin/python3 - "$work" "$runs" "$cost_runs" "$t_unsharded" "$t_sharded" "$configs" \
  "$(nproc)" <<'PY'
import json, sys
work, runs, cost_runs, t_u, t_s, configs, cores = sys.argv[1:]
runs, cost_runs, t_u, t_s, cores = int(runs), int(cost_runs), int(t_u) / 1e3, int(t_s) / 1e3, int(cores)
configs = configs.split(",")
episodes = 2 * runs * len(configs)
print(f"`ofnav compare --scenarios s2,s3 --runs {runs}` with {len(configs)} configurations "
      f"({episodes} episodes) on this {cores}-core machine:\n")
print("| | wall time [s] |\n|---|---:|")
print(f"| unsharded, `--threads 0` (all {cores} cores) | {t_u:.1f} |")
print(f"| 4-task array (1 CPU each) + merge, local Slurm cluster | {t_s:.1f} |")
print(f"\nRatio sharded / unsharded: {t_s / t_u:.2f}. The merged `runs.csv` are byte-identical.\n")
shard_walls = [json.load(open(f"{work}/sharded/shards/{k}/manifest.json"))["wall_time_s"] for k in range(4)]
print(f"The shards took {min(shard_walls):.1f}-{max(shard_walls):.1f} s each, 2 at a time on the 2 cores; "
      f"their wall times add up to {sum(shard_walls):.1f} s.\n")
print(f"Cost per run, one thread (`ofnav eval --threads 1 --runs {cost_runs}`, mean of S2 and S3):\n")
print("| configuration | S2 [s/run] | S3 [s/run] | mean [s/run] |\n|---|---:|---:|---:|")
total = 0.0
for c in configs:
    per = [json.load(open(f"{work}/cost/{c}/{s}/summary.json"))["wall_time_s"] / cost_runs
           for s in ("s2", "s3")]
    mean = sum(per) / 2
    total += mean
    print(f"| `{c}` | {per[0]:.3f} | {per[1]:.3f} | {mean:.3f} |")
print(f"| all {len(configs)} | | | {total:.3f} |")
# The unsharded run against the one-thread costs: how well 2 threads scale.
efficiency = 2 * runs * total / (cores * t_u)
print(f"\nThe unsharded run's {2 * runs} runs of each configuration cost {2 * runs * total:.1f} "
      f"CPU-s at these rates; it took {t_u:.1f} s on {cores} threads: a parallel efficiency of "
      f"{efficiency:.2f}.\n")
cpu_h = 10000 * total / 3600
print(f"A 10,000-run study of these {len(configs)} configurations on one scenario (the mean of "
      f"S2 and S3) is {cpu_h:.1f} CPU-hours (10,000 × {total:.3f} s). Projected wall time on N "
      f"nodes of C cores like these, one task per node with `--threads C`, at that efficiency:\n")
print("| nodes × cores | projected wall time |\n|---|---:|")
for n, c in [(1, cores), (1, 32), (4, 32), (16, 32), (64, 32)]:
    seconds = 3600 * cpu_h / (n * c * efficiency)
    text = (f"{seconds / 3600:.1f} h" if seconds >= 3600 else
            f"{seconds / 60:.0f} min" if seconds >= 60 else f"{seconds:.0f} s")
    print(f"| {n} × {c} | {text} |")
PY
