#!/usr/bin/env bash
# Runs an `ofnav eval` or `ofnav compare` study on a Slurm cluster, split into N shards: a job
# array of N tasks (scripts/slurm/shard.sbatch; task K runs `ofnav SUBCOMMAND ARGS --shard K/N`
# into DIR/shards/K), then one merge job (scripts/slurm/merge.sbatch, `ofnav merge` into
# DIR/result) that starts only once every task has succeeded, and is cancelled if one fails.
#
# usage: scripts/slurm/submit.sh [OPTIONS] -- eval|compare ARGS...
#   --out DIR        the study folder, new or empty (required): shards in DIR/shards/K, the
#                    merged result in DIR/result, Slurm's logs in DIR/logs
#   --shards N       number of shards, array tasks 0..N-1 (default 4)
#   --cpus C         CPUs per task, passed to ofnav as --threads (default 2: one physical
#                    core on nodes with two hardware threads, where Slurm allocates whole
#                    cores anyway)
#   --time T         time limit of each task and of the merge, in sbatch's format
#                    (default 2:00:00)
#   --mem M          memory per task and for the merge, in sbatch's format (default: the
#                    cluster's)
#   --partition P    partition (default: the cluster's default partition)
#   --ofnav BIN      the ofnav binary (default: build/ofnav in this repository)
#   --wait           wait for the merge job; exit 0 only if it COMPLETED
#   --timeout S      with --wait: give up after S seconds, cancel both jobs and exit 1
#                    (default: wait for ever)
#   -h, --help       print this and exit
# ARGS are the subcommand's arguments, without --shard, --threads or --out, which are set
# per task. Both jobs run in the current folder (sbatch --chdir), so relative paths in ARGS
# resolve as they do here. Options also take the --option=VALUE form.
#
# example, on the local cluster of scripts/slurm/local-cluster.sh:
#   eval "$(scripts/slurm/local-cluster.sh start)"
#   scripts/slurm/submit.sh --shards 4 --out out/study --wait -- \
#     eval --scenario scenarios/s1.yaml --runs 100 --seed 1
#
# exit status: 0 submitted (with --wait: the merge COMPLETED), 1 a submission failed, or with
# --wait the merge did not complete or the timeout passed, 2 bad usage.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)

usage() {
  sed -n '/^# usage:/,/^set -euo pipefail/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'
}

die() {  # die STATUS MESSAGE...
  local status=$1
  shift
  echo "submit.sh: $*" >&2
  exit "$status"
}

shards=4
cpus=2
time_limit=2:00:00
mem=''
partition=''
out=''
ofnav=$repo/build/ofnav
wait_for_merge=0
timeout=''

while (($# > 0)); do
  opt=$1
  # --option=VALUE: split it into --option VALUE.
  if [[ $opt == --*=* ]]; then
    shift
    set -- "${opt%%=*}" "${opt#*=}" "$@"
    opt=$1
  fi
  case $opt in
    --shards | --cpus | --time | --mem | --partition | --out | --ofnav | --timeout)
      (($# >= 2)) || die 2 "$opt needs a value (see --help)"
      value=$2
      shift 2
      case $opt in
        --shards) shards=$value ;;
        --cpus) cpus=$value ;;
        --time) time_limit=$value ;;
        --mem) mem=$value ;;
        --partition) partition=$value ;;
        --out) out=$value ;;
        --ofnav) ofnav=$value ;;
        --timeout) timeout=$value ;;
      esac
      ;;
    --wait) wait_for_merge=1; shift ;;
    -h | --help) usage; exit 0 ;;
    --) shift; break ;;
    -*) die 2 "unknown option '$opt' (see --help)" ;;
    *) break ;;  # the subcommand, without a `--` before it
  esac
done

# ---- check the inputs
(($# >= 1)) || die 2 "no subcommand: usage: submit.sh [OPTIONS] -- eval|compare ARGS..."
subcommand=$1
shift
args=("$@")
case $subcommand in
  eval | compare) ;;
  *) die 2 "the subcommand must be eval or compare, not '$subcommand'" ;;
esac
for arg in "${args[@]}"; do
  case $arg in
    --shard | --shard=* | --threads | --threads=* | --out | --out=*)
      die 2 "ARGS must not contain ${arg%%=*}: submit.sh sets --shard, --threads and --out" \
        "(use submit.sh's --shards, --cpus and --out)"
      ;;
  esac
done
[[ $shards =~ ^[1-9][0-9]*$ ]] || die 2 "--shards must be an integer >= 1, not '$shards'"
[[ $cpus =~ ^[1-9][0-9]*$ ]] || die 2 "--cpus must be an integer >= 1, not '$cpus'"
[[ -n $time_limit ]] || die 2 "--time must not be empty"
if [[ -n $timeout ]]; then
  [[ $timeout =~ ^[1-9][0-9]*$ ]] || die 2 "--timeout must be a number of seconds >= 1, not '$timeout'"
  ((wait_for_merge)) || die 2 "--timeout needs --wait"
fi
[[ -n $out ]] || die 2 "--out DIR is required (the study folder)"

# The binary: a name without a slash is looked up in PATH; either way it is made absolute,
# since the jobs may run in another folder than this script's.
if [[ $ofnav != */* ]]; then
  ofnav=$(command -v "$ofnav") || die 2 "--ofnav: '$ofnav' not found in PATH"
fi
[[ $ofnav == /* ]] || ofnav=$PWD/$ofnav
[[ -f $ofnav && -x $ofnav ]] || die 2 "the ofnav binary '$ofnav' does not exist or is not executable (build it, or pass --ofnav BIN)"

[[ $out == /* ]] || out=$PWD/$out
if [[ -e $out && ! -d $out ]]; then
  die 2 "--out '$out' exists and is not a folder"
fi
if [[ -d $out && -n $(ls -A "$out") ]]; then
  die 2 "--out '$out' is not empty: give a new folder, so that no shard of another study is merged"
fi
# sbatch --export splits its list at commas.
[[ $ofnav != *,* && $out != *,* ]] || die 2 "the ofnav binary and --out paths must not contain commas"
command -v sbatch > /dev/null || die 2 "sbatch not found: is Slurm installed (and SLURM_CONF set)?"
mkdir -p "$out/shards" "$out/logs"
out=$(cd "$out" && pwd)

# ---- submit
# Options both jobs share. Each job writes its log to DIR/logs: %x is the job name, %A the
# array's job id, %a the task, %j the merge's job id.
common=(--chdir "$PWD" --time "$time_limit")
[[ -z $partition ]] || common+=(--partition "$partition")
[[ -z $mem ]] || common+=(--mem "$mem")
common+=(--export "ALL,OFNAV=$ofnav,OFNAV_STUDY_OUT=$out,OFNAV_SHARDS=$shards")
shard_opts=(--job-name ofnav-shard --cpus-per-task "$cpus" "${common[@]}"
  --output "$out/logs/%x-%A_%a.out")
shard_job=("$here/shard.sbatch" "$subcommand" "${args[@]}")
merge_opts=(--job-name ofnav-merge --cpus-per-task 1 --kill-on-invalid-dep=yes "${common[@]}"
  --output "$out/logs/%x-%j.out")
merge_job=("$here/merge.sbatch")

# sbatch --parsable prints "JOBID" or "JOBID;CLUSTER".
array_id=$(sbatch --parsable --array="0-$((shards - 1))" "${shard_opts[@]}" "${shard_job[@]}") ||
  die 1 "sbatch of the shard array failed"
array_id=${array_id%%;*}
if ! merge_id=$(sbatch --parsable --dependency="afterok:$array_id" "${merge_opts[@]}" \
  "${merge_job[@]}"); then
  scancel "$array_id" || true
  die 1 "sbatch of the merge job failed; cancelled the shard array $array_id"
fi
merge_id=${merge_id%%;*}

quoted() {  # each word with a space before it, single-quoted where the shell needs it
  local word
  for word in "$@"; do
    if [[ $word =~ ^[A-Za-z0-9_./:=%+,@-]+$ ]]; then
      printf ' %s' "$word"
    else
      printf " '%s'" "${word//\'/\'\\\'\'}"
    fi
  done
}
cat <<EOF
submitted ofnav $subcommand in $shards shards to $out
  shard array: job $array_id (tasks 0-$((shards - 1)), CPUs per task: $cpus; logs $out/logs/ofnav-shard-${array_id}_K.out)
  merge:       job $merge_id (after every task succeeded; logs $out/logs/ofnav-merge-$merge_id.out)
watch:   squeue -j $array_id,$merge_id    scontrol show job $merge_id
cancel:  scancel $array_id $merge_id
If a shard fails, the merge is cancelled. Re-run the failed shard K (or a list, K=2,5) alone,
then the merge, with:
  K=2
  jid=\$(sbatch --parsable --array="\$K"$(quoted "${shard_opts[@]}" "${shard_job[@]}"))
  sbatch --dependency="afterok:\$jid"$(quoted "${merge_opts[@]}" "${merge_job[@]}")
EOF

((wait_for_merge)) || exit 0

# ---- wait for the merge
# Polls `scontrol show job` every second instead of using `sbatch --wait`, which (Slurm
# 22.05) exits 0 for a merge cancelled because a shard failed (JobState=CANCELLED,
# Reason=DependencyNeverSatisfied, ExitCode=0:0). scontrol needs no accounting storage
# (sacct does not work with accounting_storage/none, as on the local cluster), tells the
# final state and the shards that failed, and lets --timeout cancel both jobs. slurmctld
# keeps an ended job for MinJobAge (300 s by default), far longer than the poll interval;
# sacct is only a fallback for a job it has already dropped.

field() {  # field NAME LINE: the value of NAME=VALUE in a `scontrol -o show job` line
  [[ $2 =~ (^|[[:space:]])$1=([^[:space:]]*) ]] && echo "${BASH_REMATCH[2]}"
}

# job_state ID prints "STATE REASON"; "GONE -" once Slurm no longer knows the job;
# "UNREACHABLE MESSAGE" while scontrol cannot reach slurmctld (a restart, say).
job_state() {
  local line state
  if line=$(scontrol -o show job "$1" 2>&1) && [[ -n $line ]]; then
    echo "$(field JobState "$line") $(field Reason "$line")"
  elif [[ $line == *"Invalid job id"* ]]; then
    if state=$(sacct -n -X -P -j "$1" -o State 2>/dev/null) && [[ -n $state ]]; then
      echo "${state%% *} -"
    else
      echo "GONE -"
    fi
  else
    echo "UNREACHABLE ${line//$'\n'/ }"
  fi
}

report_shards() {  # one line per array task that did not complete
  local line task state code
  while IFS= read -r line; do
    task=$(field ArrayTaskId "$line") || continue
    state=$(field JobState "$line") || continue
    code=$(field ExitCode "$line") || code='?'
    [[ $state == COMPLETED ]] ||
      echo "  shard $task: $state (exit code $code), log $out/logs/ofnav-shard-${array_id}_$task.out" >&2
  done < <(scontrol -o show job "$array_id" 2>/dev/null || true)
}

start=$SECONDS
last=''
while true; do
  read -r state reason < <(job_state "$merge_id")
  if [[ $state == GONE ]]; then
    echo "submit.sh: Slurm no longer knows the merge job $merge_id; its result is unknown" >&2
    exit 1
  fi
  if [[ "$state $reason" != "$last" ]]; then
    echo "merge job $merge_id: $state ($reason) after $((SECONDS - start)) s" >&2
    last="$state $reason"
  fi
  case $state in
    COMPLETED)
      echo "COMPLETED: the merged result is in $out/result"
      exit 0
      ;;
    FAILED | CANCELLED | TIMEOUT | NODE_FAIL | PREEMPTED | BOOT_FAIL | DEADLINE | OUT_OF_MEMORY)
      echo "$state: the merge job $merge_id did not complete (reason: $reason)"
      report_shards
      echo "see $out/logs/; the commands above re-run a shard and the merge" >&2
      exit 1
      ;;
  esac
  if [[ -n $timeout ]] && ((SECONDS - start >= timeout)); then
    echo "submit.sh: timed out after $timeout s; cancelling jobs $array_id and $merge_id" >&2
    scancel "$array_id" "$merge_id" || true
    exit 1
  fi
  sleep 1
done
