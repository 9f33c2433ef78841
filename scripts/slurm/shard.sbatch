#!/usr/bin/env bash
# One task of a sharded ofnav study: a Slurm job-array task that runs shard
# $SLURM_ARRAY_TASK_ID of $OFNAV_SHARDS of an `ofnav eval` or `ofnav compare` and writes it to
# $OFNAV_STUDY_OUT/shards/$SLURM_ARRAY_TASK_ID. Submitted by scripts/slurm/submit.sh, which
# sets the environment, the array range, --output, --chdir and the resources; the #SBATCH
# lines below are only defaults for a hand-made submission.
#
# usage: sbatch --array=0-$((N - 1)) \
#          --export=ALL,OFNAV=BIN,OFNAV_STUDY_OUT=DIR,OFNAV_SHARDS=N \
#          scripts/slurm/shard.sbatch eval|compare ARGS...
#   OFNAV            the ofnav binary (an absolute path)
#   OFNAV_STUDY_OUT  the study folder
#   OFNAV_SHARDS     N, the number of shards
# ARGS are the subcommand's own arguments, without --shard, --threads and --out (set here)
# or --quiet (added here). The task's exit status is ofnav's.
#
#SBATCH --job-name=ofnav-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --time=2:00:00
set -euo pipefail

: "${OFNAV:?OFNAV (the ofnav binary) is not set; submit with scripts/slurm/submit.sh}"
: "${OFNAV_STUDY_OUT:?OFNAV_STUDY_OUT (the study folder) is not set}"
: "${OFNAV_SHARDS:?OFNAV_SHARDS (the number of shards) is not set}"
: "${SLURM_ARRAY_TASK_ID:?not a job-array task: submit with sbatch --array=0-N-1}"
if (($# < 1)); then
  echo "shard.sbatch: usage: shard.sbatch eval|compare ARGS..." >&2
  exit 2
fi
subcommand=$1
shift
case $subcommand in
  eval | compare) ;;
  *)
    echo "shard.sbatch: the subcommand must be eval or compare, not '$subcommand'" >&2
    exit 2
    ;;
esac

shard=$SLURM_ARRAY_TASK_ID
threads=${SLURM_CPUS_PER_TASK:-1}
echo "shard.sbatch: shard $shard/$OFNAV_SHARDS of ofnav $subcommand on $(uname -n)," \
  "threads: $threads, job ${SLURM_ARRAY_JOB_ID:-?}_$shard, in $PWD" >&2

# exec: ofnav receives Slurm's SIGTERM (scancel, time limit) itself, and its exit status
# is the task's.
exec "$OFNAV" "$subcommand" "$@" --shard "$shard/$OFNAV_SHARDS" --threads "$threads" \
  --out "$OFNAV_STUDY_OUT/shards/$shard" --quiet
