#!/usr/bin/env bash
# A single-node Slurm cluster on localhost, for tests and laptops: one munged, one slurmctld
# and one slurmd, addressed on 127.0.0.1 only, with a fresh munge key and every file they use
# (configuration, key, sockets, pid files, logs, spool and state) in one state directory.
# Run it as root (the daemons run as root: SlurmUser=root).
#
# usage: scripts/slurm/local-cluster.sh start|stop|status
#   start   start the three daemons, wait until the node is idle, and print
#           `export SLURM_CONF=DIR/slurm.conf` on stdout, so that
#             eval "$(scripts/slurm/local-cluster.sh start)"
#           points sbatch, squeue, sinfo... at the cluster (under `set -e`, write
#             conf=$(scripts/slurm/local-cluster.sh start); eval "$conf"
#           since `eval "$(...)"` hides a failure). Fails (exit 1, with the tail of
#           each daemon's log on stderr, and whatever it started stopped again) if the node
#           is not idle within OFNAV_SLURM_START_TIMEOUT seconds (default 60).
#   stop    cancel the cluster's jobs, stop the daemons this script started (by their pid
#           files: SIGTERM, then SIGKILL after ~10 s), and the job processes of a slurmd
#           that had died, check that none is left, and remove the state directory.
#           Does nothing, successfully, when nothing runs. Never kills by name.
#   status  say whether each daemon runs and print sinfo's view of the node; exit 0 only if
#           all three run.
#
# environment:
#   OFNAV_SLURM_DIR            state directory (default /tmp/ofnav-slurm)
#   OFNAV_SLURM_CTLD_PORT      slurmctld's port (default 16817)
#   OFNAV_SLURM_SLURMD_PORT    slurmd's port (default 16818)
#   OFNAV_SLURM_START_TIMEOUT  seconds `start` waits for the node to be idle (default 60)
#   OFNAV_SLURM_KEEP=1         `stop` (and a failed `start`) keep the state directory, for its
#                              logs; the next `start` wipes it
# Two clusters can run side by side with different directories and ports.
#
# exit status: 0 success, 1 the cluster failed to start or to stop (or, for status, is not
# running), 2 bad usage.
set -euo pipefail

dir=${OFNAV_SLURM_DIR:-/tmp/ofnav-slurm}
case $dir in /*) ;; *) dir=$PWD/$dir ;; esac  # slurm.conf needs absolute paths
dir=${dir%/}
ctld_port=${OFNAV_SLURM_CTLD_PORT:-16817}
slurmd_port=${OFNAV_SLURM_SLURMD_PORT:-16818}
start_timeout=${OFNAV_SLURM_START_TIMEOUT:-60}

conf=$dir/slurm.conf
marker=$dir/.ofnav-local-cluster  # tells `start` and `stop` that the directory is ours
munge_socket=$dir/munge/munge.socket
daemons=(slurmd slurmctld munged)  # in the order they are stopped

usage() {
  echo "usage: $0 start|stop|status" >&2
  exit 2
}

log() { echo "local-cluster: $*" >&2; }

pidfile() { echo "$dir/run/$1.pid"; }

now_ms() {  # milliseconds since the epoch (bash >= 5), or whole seconds of this shell
  if [[ -n ${EPOCHREALTIME:-} ]]; then
    local us=${EPOCHREALTIME/[.,]/}
    echo $((us / 1000))
  else
    echo $((SECONDS * 1000))
  fi
}

# Whether process $1 runs: it exists and is not a zombie (an exited daemon stays one until
# init reaps it, which can take seconds in a container, and `kill -0` still finds it).
alive() {
  local stat
  stat=$(ps -o stat= -p "$1" 2>/dev/null) || return 1
  [[ -n $stat && $stat != Z* ]]
}

# The pid of daemon $1 if its pid file names a live process of that name; fails otherwise.
# Checking the name guards against a stale pid file whose pid was reused.
live_pid() {
  local file pid comm
  file=$(pidfile "$1")
  [[ -r $file ]] || return 1
  pid=$(tr -dc '0-9' < "$file")
  [[ -n $pid ]] && alive "$pid" || return 1
  comm=$(ps -o comm= -p "$pid" 2>/dev/null) || return 1
  [[ $comm == "$1" ]] || return 1
  echo "$pid"
}

any_running() {
  local d
  for d in "${daemons[@]}"; do
    live_pid "$d" > /dev/null && return 0
  done
  return 1
}

print_logs() {
  local d file
  for d in munged slurmctld slurmd; do
    file=$dir/log/$d.log
    echo "---- last 30 lines of $file" >&2
    if [[ -s $file ]]; then tail -n 30 "$file" >&2; else echo "(empty or missing)" >&2; fi
  done
}

# Cancels every job of the cluster, so that no slurmstepd or job process outlives slurmd, and
# waits up to 10 s for the queue to drain. Best effort: slurmctld may be gone already.
cancel_jobs() {
  live_pid slurmctld > /dev/null || return 0
  local ids i
  ids=$(SLURM_CONF=$conf squeue -h -o %F 2>/dev/null | sort -u) || return 0
  [[ -n $ids ]] || return 0
  # shellcheck disable=SC2086 # one job id a word
  SLURM_CONF=$conf scancel $ids 2>/dev/null || true
  for ((i = 0; i < 20; i++)); do
    [[ -z $(SLURM_CONF=$conf squeue -h -o %i 2>/dev/null) ]] && return 0
    sleep 0.5
  done
  log "warning: jobs still queued after 10 s; stopping the daemons anyway"
}

# Pids of the slurmstepd processes (one per running job step) that this cluster's slurmd
# started and that are still alive (slurmd hands them SLURM_CONF=<our slurm.conf>), with
# every descendant of theirs: the jobs' processes.
leftover_pids() {
  local pid ppid stat comm
  local -A found=()
  local table
  table=$(ps -e -o pid= -o ppid= -o stat= -o comm=)
  while read -r pid ppid stat comm; do
    [[ $comm == slurmstepd && $stat != Z* ]] || continue
    if tr '\0' '\n' 2>/dev/null < "/proc/$pid/environ" | grep -qxF "SLURM_CONF=$conf"; then
      found[$pid]=1
    fi
  done <<< "$table"
  ((${#found[@]})) || return 0
  local grew=1
  while ((grew)); do
    grew=0
    while read -r pid ppid stat comm; do
      if [[ -n ${found[$ppid]:-} && -z ${found[$pid]:-} && $stat != Z* ]]; then
        found[$pid]=1
        grew=1
      fi
    done <<< "$table"
  done
  printf '%s\n' "${!found[@]}"
}

# SIGTERM, then SIGKILL after ~10 s, for each daemon whose pid file names a live process.
stop_daemons() {
  local d pid i failed=0
  for d in "${daemons[@]}"; do
    pid=$(live_pid "$d") || continue
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < 50; i++)); do
      alive "$pid" || break
      sleep 0.2
    done
    if alive "$pid"; then
      log "$d (pid $pid) ignored SIGTERM for 10 s; sending SIGKILL"
      kill -KILL "$pid" 2>/dev/null || true
      for ((i = 0; i < 10; i++)); do
        alive "$pid" || break
        sleep 0.2
      done
    fi
    if alive "$pid"; then
      log "error: $d (pid $pid) is still running"
      failed=1
    fi
  done
  return "$failed"
}

# SIGTERM, then SIGKILL after 5 s, for the slurmstepd processes slurmd left behind and their
# jobs (see leftover_pids): there are some only if slurmctld or slurmd had died, so that
# cancel_jobs could not cancel the jobs. The pids are collected before any is signalled,
# since a job's processes are reparented once their slurmstepd is gone.
stop_leftovers() {
  local pids=() left pid i
  mapfile -t pids < <(leftover_pids)
  ((${#pids[@]})) || return 0
  log "stopping the job processes the cluster left behind: ${pids[*]}"
  kill -TERM "${pids[@]}" 2>/dev/null || true
  for ((i = 0; i <= 25; i++)); do
    left=()
    for pid in "${pids[@]}"; do
      alive "$pid" && left+=("$pid")
    done
    ((${#left[@]})) || return 0
    ((i < 25)) && sleep 0.2
  done
  kill -KILL "${left[@]}" 2>/dev/null || true
  sleep 0.5
  for pid in "${left[@]}"; do
    if alive "$pid"; then
      log "error: process $pid is still running"
      return 1
    fi
  done
}

write_conf() {
  # slurmd -C prints this machine's node line, e.g.
  #   NodeName=vm CPUs=2 Boards=1 SocketsPerBoard=1 CoresPerSocket=2 ... RealMemory=24105
  # (it reads no configuration; SLURM_CONF is cleared in case it names a stopped cluster).
  local line words word node='' cpus='' mem=''
  line=$(SLURM_CONF=/dev/null slurmd -C | head -n 1)
  read -ra words <<< "$line"
  for word in "${words[@]}"; do
    case $word in
      NodeName=*) node=${word#NodeName=} ;;
      CPUs=*) cpus=${word#CPUs=} ;;
      RealMemory=*) mem=${word#RealMemory=} ;;
    esac
  done
  if [[ -z $node || -z $cpus || -z $mem ]]; then
    log "error: cannot parse \`slurmd -C\`: $line"
    return 1
  fi
  # slurmd drains a node whose memory is below the configured RealMemory: leave a margin.
  local margin=$((mem / 50 > 64 ? mem / 50 : 64))
  mem=$((mem > 2 * margin ? mem - margin : 1))

  # Slurm has no bind-address setting: its daemons listen on every interface, or, with
  # NoCtldInAddrAny/NoInAddrAny, on their own host's address only. So the node is called
  # `localhost` (slurmd -N localhost), whatever this machine's name resolves to (127.0.1.1 on
  # a laptop, a bridge address in a container), and both daemons listen on 127.0.0.1 only.
  node=localhost

  cat > "$conf" <<EOF
# Written by scripts/slurm/local-cluster.sh: a single-node cluster on loopback.
ClusterName=ofnav-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
# Listen on the hosts' own addresses (127.0.0.1), not on every interface.
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
# No mail: without this slurmctld logs "Configured MailProg is invalid".
MailProg=/bin/true
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$(pidfile slurmctld)
SlurmdPidFile=$(pidfile slurmd)
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=$node NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  echo "$node CPUs=$cpus RealMemory=${mem}M"
}

# Polls every 0.5 s, up to $start_timeout s, until `$@` succeeds; fails early if a daemon
# that should run has died.
wait_for() {
  local what=$1 i d
  shift
  for ((i = 0; i < start_timeout * 2; i++)); do
    "$@" && return 0
    for d in "${started[@]}"; do
      if ! live_pid "$d" > /dev/null; then
        log "error: $d died while waiting for $what"
        return 1
      fi
    done
    sleep 0.5
  done
  log "error: timed out after ${start_timeout} s waiting for $what"
  return 1
}

munge_ready() { [[ -S $munge_socket ]] && live_pid munged > /dev/null; }
node_state=''
node_idle() {
  node_state=$(SLURM_CONF=$conf sinfo -h -N -o %T 2>&1) || true
  [[ $node_state == idle ]]
}

# Prints the daemons' logs, stops what was started, removes the state directory (unless
# OFNAV_SLURM_KEEP=1) and exits 1.
fail_start() {
  print_logs
  log "start failed; stopping what was started"
  if stop_daemons && [[ ${OFNAV_SLURM_KEEP:-0} != 1 ]]; then
    rm -rf "$dir"
  else
    log "kept $dir"
  fi
  exit 1
}

cmd_start() {
  if (($(id -u) != 0)); then
    log "error: run as root (the daemons run as SlurmUser=root)"
    exit 1
  fi
  if any_running; then
    log "error: already running (state directory $dir); run \`$0 stop\` first"
    exit 1
  fi
  local cmd
  for cmd in munged slurmd slurmctld sinfo squeue scancel; do
    if ! command -v "$cmd" > /dev/null; then
      log "error: $cmd not found (install munge, slurmctld, slurmd and slurm-client)"
      exit 1
    fi
  done
  if [[ -e $dir && ! -e $marker && -n $(ls -A "$dir" 2>/dev/null) ]]; then
    log "error: $dir exists and was not made by this script; set OFNAV_SLURM_DIR elsewhere"
    exit 2
  fi
  # A directory left by an earlier run (OFNAV_SLURM_KEEP=1, or a crash): start afresh.
  rm -rf "$dir"
  mkdir -p "$dir"
  chmod 0755 "$dir"  # munged refuses group- or world-writable directories
  touch "$marker"
  mkdir -m 0755 "$dir/munge" "$dir/run" "$dir/log" "$dir/state" "$dir/spool"
  local t0
  t0=$(now_ms)
  started=()

  # munge key: 1024 random bytes, readable by its owner only.
  head -c 1024 /dev/urandom > "$dir/munge/munge.key"
  chmod 0400 "$dir/munge/munge.key"
  # The daemons fork into the background and write their own pid files. Their output goes
  # to stderr: stdout is the `export` line that the caller's $(...) waits for.
  munged --key-file="$dir/munge/munge.key" --socket="$munge_socket" \
    --pid-file="$(pidfile munged)" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed" < /dev/null >&2 || fail_start
  started+=(munged)
  wait_for "munged's socket" munge_ready || fail_start

  local node
  node=$(write_conf) || fail_start
  slurmctld -f "$conf" < /dev/null >&2 || fail_start
  started+=(slurmctld)
  slurmd -N "${node%% *}" -f "$conf" < /dev/null >&2 || fail_start
  started+=(slurmd)
  if ! wait_for "node ${node%% *} to be idle" node_idle; then
    log "last \`sinfo -h -N -o %T\`: ${node_state:-(nothing)}"
    fail_start
  fi

  echo "export SLURM_CONF=$conf"
  local ms=$(($(now_ms) - t0))
  log "up in $((ms / 1000)).$((ms % 1000 / 100)) s: node $node idle in partition local;" \
    "slurmctld on 127.0.0.1:$ctld_port; state in $dir"
}

cmd_stop() {
  if [[ ! -e $dir ]]; then
    log "not running (no $dir)"
    return 0
  fi
  if [[ ! -e $marker ]]; then
    log "error: $dir was not made by this script; not touching it"
    exit 1
  fi
  local was_running=0
  any_running && was_running=1
  cancel_jobs
  if ! stop_daemons; then
    log "error: could not stop every daemon; keeping $dir"
    exit 1
  fi
  stop_leftovers || { log "error: processes left behind; keeping $dir"; exit 1; }
  if [[ ${OFNAV_SLURM_KEEP:-0} == 1 ]]; then
    log "stopped; kept $dir"
  else
    rm -rf "$dir"
    if ((was_running)); then log "stopped; removed $dir"; else log "not running; removed $dir"; fi
  fi
}

cmd_status() {
  local d pid state=0
  for d in munged slurmctld slurmd; do
    if pid=$(live_pid "$d"); then
      echo "$d: running (pid $pid)"
    else
      echo "$d: not running"
      state=1
    fi
  done
  if ((state == 0)); then
    echo "SLURM_CONF=$conf"
    SLURM_CONF=$conf sinfo -N -o '%N %P %T %c %m' || state=1
  fi
  return "$state"
}

(($# == 1)) || usage
[[ -n $dir ]] || { log "error: OFNAV_SLURM_DIR must not be /"; exit 2; }
for n in "$ctld_port" "$slurmd_port" "$start_timeout"; do
  [[ $n =~ ^[1-9][0-9]*$ ]] || { log "error: ports and timeout must be positive integers, not '$n'"; exit 2; }
done
case $1 in
  start) cmd_start ;;
  stop) cmd_stop ;;
  status) cmd_status ;;
  *) usage ;;
esac
