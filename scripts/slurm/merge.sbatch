#!/usr/bin/env bash
# The last job of a sharded ofnav study: merges the N shard folders
# $OFNAV_STUDY_OUT/shards/0 ... shards/N-1 into $OFNAV_STUDY_OUT/result with `ofnav merge`.
# Submitted by scripts/slurm/submit.sh with --dependency=afterok on the shard array, so it
# runs only once every shard has succeeded. The shards are listed one by one, from 0 to N-1,
# so that a missing one is named by `ofnav merge`, which exits 2 on a missing, duplicated or
# foreign shard. The #SBATCH lines are defaults; submit.sh sets --time, --output and --chdir.
#
# usage: sbatch --export=ALL,OFNAV=BIN,OFNAV_STUDY_OUT=DIR,OFNAV_SHARDS=N \
#          scripts/slurm/merge.sbatch
# The job's exit status is ofnav merge's.
#
#SBATCH --job-name=ofnav-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=1:00:00
set -euo pipefail

: "${OFNAV:?OFNAV (the ofnav binary) is not set; submit with scripts/slurm/submit.sh}"
: "${OFNAV_STUDY_OUT:?OFNAV_STUDY_OUT (the study folder) is not set}"
: "${OFNAV_SHARDS:?OFNAV_SHARDS (the number of shards) is not set}"
if ! [[ $OFNAV_SHARDS =~ ^[1-9][0-9]*$ ]]; then
  echo "merge.sbatch: OFNAV_SHARDS must be a positive integer, not '$OFNAV_SHARDS'" >&2
  exit 2
fi

shards=()
for ((k = 0; k < OFNAV_SHARDS; k++)); do
  shards+=("$OFNAV_STUDY_OUT/shards/$k")
done
echo "merge.sbatch: merging $OFNAV_SHARDS shards into $OFNAV_STUDY_OUT/result" \
  "on $(uname -n), job ${SLURM_JOB_ID:-?}" >&2

exec "$OFNAV" merge --out "$OFNAV_STUDY_OUT/result" "${shards[@]}"
