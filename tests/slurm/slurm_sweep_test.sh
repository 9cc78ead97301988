#!/bin/bash
# experiments/slurm/sweep_array.sbatch under a real Slurm. Starts a private
# single-node cluster (its own munged, slurmctld and slurmd; config, munge
# key, sockets, state, spool, pid files and logs in one temporary folder;
# TCP ports chosen at run time), then:
#   1. submits tests/data/slurm_sweep.yaml (6 cells) as the template's job
#      array of 4 shards with `sbatch --wait`, and the merge as the README's
#      dependent job (afterany) beside it;
#   2. checks that every array task and the merge job exited 0 (the sbatch
#      --wait statuses and scontrol's job records: there is no accounting, so
#      no sacct), that every cell ran exactly once and in its own shard (the
#      tasks' output files, one attempt line in each cell's log.txt, one
#      folder with summary.json per cell, nothing else), and that the merged
#      results.csv and summary.csv equal those of a local `coverwalk sweep` of
#      the same file, column by column but the wall times;
#   3. removes one cell's folder (as a task pre-empted before it reached
#      the cell leaves it: a merge reports it missing), checks that `sbatch
#      --array=1` without SHARDS is refused before anything runs, resubmits
#      that shard as the README says (`SHARDS=4 sbatch --array=1`), and
#      checks that only that cell ran again and that a merge gives the same
#      results again.
#
#   tests/slurm/slurm_sweep_test.sh COVERWALK SOURCE_DIR
#
# Exit status: 0 passed; 77 skipped, only when Slurm cannot start here (a
# binary missing, a daemon not up in time: stderr names which and shows the
# daemon's log); anything else is a failure, and once the node is up every
# failure is one. The system's /etc/slurm, /etc/munge and daemons are never
# used, and every daemon started here is stopped on exit (success, failure,
# SIGINT, SIGTERM, SIGHUP; a watchdog does it should this script be killed
# with SIGKILL), with the jobs' processes, and the folder removed. It needs
# no root: every daemon runs as the user who runs the test (SlurmUser and
# SlurmdUser), and a slurmd that is not root runs its own user's jobs (this
# passes as root and as nobody).
set -euo pipefail

readonly kSkip=77
readonly kShards=4
readonly kStartTimeout=60  # s for each daemon to come up (a loaded machine)
readonly kJobTimeout=180   # s for each sbatch --wait
# Columns left out when comparing the Slurm run's reports with the local
# run's: the wall times, which differ between any two runs. results.csv:
# seconds_to_95 and seconds_to_100 (the roadmap's time to 95 % and 100 %
# coverage) and total_seconds (the cell's whole plan run); summary.csv:
# total_seconds' median, min and max. Every other column is compared, as
# text. There are no path columns (a cell's config path is in its
# summary.json, not compared). The test fails if one of these columns is no
# longer there, so that the list stays true.
readonly kResultsTimeColumns="seconds_to_95,seconds_to_100,total_seconds"
readonly kSummaryTimeColumns="total_seconds_median,total_seconds_min,total_seconds_max"

start_seconds=$SECONDS
say() { echo "slurm_sweep_test: [$((SECONDS - start_seconds)) s] $*" >&2; }

if (($# != 2)); then
  echo "usage: $0 COVERWALK SOURCE_DIR" >&2
  exit 2
fi
coverwalk=$(realpath -e "$1")
src=$(realpath -e "$2")
readonly coverwalk src
readonly template=$src/experiments/slurm/sweep_array.sbatch
readonly sweep=$src/tests/data/slurm_sweep.yaml
for f in "$template" "$sweep"; do
  [[ -r $f ]] || { echo "slurm_sweep_test: no $f" >&2; exit 2; }
done
[[ -x $coverwalk ]] || { echo "slurm_sweep_test: $coverwalk is not executable" >&2; exit 2; }

# ------------------------------------------------------------------ skipping

skip() {
  echo "slurm_sweep_test: SKIPPED: $*" >&2
  exit "$kSkip"
}

# The daemons live in sbin, which a non-root PATH may lack.
PATH=$PATH:/usr/local/sbin:/usr/sbin:/sbin
missing=()
for b in sbatch scontrol sinfo squeue scancel slurmctld slurmd munged mungekey \
  munge unmunge; do
  command -v "$b" > /dev/null || missing+=("$b")
done
((${#missing[@]} == 0)) ||
  skip "not installed: ${missing[*]} (Debian: apt-get install slurm-wlm munge)"

# Nothing of the caller's Slurm session (this may itself run in a job) or of
# the template's optional variables reaches the private cluster.
for v in $(compgen -e); do
  case $v in
    SLURM_* | SBATCH_* | SALLOC_* | SRUN_* | SQUEUE_* | SINFO_* | SCONTROL_*) unset "$v" ;;
  esac
done
unset SHARDS JOBS SWEEP DIR COVERWALK

# ------------------------------------------------------------ the temp folder

tmp=$(mktemp -d "${TMPDIR:-/tmp}/coverwalk-slurm.XXXXXX")
readonly tmp
# munged requires every folder above its socket to be searchable by all.
chmod 711 "$tmp"
readonly conf=$tmp/slurm.conf
readonly sock=$tmp/run/munge.socket
mkdir -m 700 "$tmp/munge"  # key, seed
mkdir -m 711 "$tmp/run"    # socket, pid files
mkdir "$tmp/log" "$tmp/submit"
: > "$tmp/pids"  # every daemon started, for the watchdog

# Every Slurm command starts with "${sl[@]}": this cluster's config, and no
# SLURM_CONF in this script's own environment, so that the processes that
# carry it are this cluster's (cluster_processes). An array, not a function,
# so that a daemon started with "${sl[@]}" ... & has the pid in $!.
readonly sl=(env SLURM_CONF="$conf")

# ------------------------------------------------------------------ stopping

slurm_up=0
munged_pid='' ctld_pid='' slurmd_pid='' watchdog_pid=''
background=()  # sbatch --wait and other waiters started here

# Whether process $1 runs (not a zombie), from /proc: no procps needed.
alive() {
  local stat
  [[ -n $1 ]] && { stat=$(< "/proc/$1/stat"); } 2> /dev/null || return 1
  stat=${stat##*) }
  [[ ${stat%% *} != Z ]]
}

# Stops a daemon of this script: SIGTERM, then SIGKILL after 15 s.
stop_pid() {
  local pid=$1 i
  [[ -n $pid ]] || return 0
  kill -TERM "$pid" 2> /dev/null || true
  for ((i = 0; i < 150; ++i)); do
    alive "$pid" || break
    sleep 0.1
  done
  alive "$pid" && kill -KILL "$pid" 2> /dev/null
  wait "$pid" 2> /dev/null || true
}

# The processes whose environment holds this cluster's SLURM_CONF: slurmstepd
# and the jobs' processes, which slurmd starts outside this script's tree.
cluster_processes() {
  local p
  for p in /proc/[0-9]*; do
    grep -qzxF "SLURM_CONF=$conf" "$p/environ" 2> /dev/null && echo "${p#/proc/}"
  done
  return 0
}

stepd_running() {
  local p
  for p in $(cluster_processes); do
    [[ $(cat "/proc/$p/comm" 2> /dev/null) == slurmstepd ]] && return 0
  done
  return 1
}

kill_cluster_processes() {
  local pids
  mapfile -t pids < <(cluster_processes)
  ((${#pids[@]} > 0)) || return 0
  say "stopping the cluster's remaining processes:"
  ps -o pid=,ppid=,args= -p "$(IFS=,; echo "${pids[*]}")" >&2 2> /dev/null || true
  kill -TERM "${pids[@]}" 2> /dev/null || true
  sleep 2
  mapfile -t pids < <(cluster_processes)
  ((${#pids[@]} == 0)) || kill -KILL "${pids[@]}" 2> /dev/null || true
}

show_logs() {
  local f
  for f in "$tmp"/log/* "$tmp"/submit/*.out "$tmp"/sweep/cells/*/error.txt; do
    [[ -s $f ]] || continue
    echo "---- last lines of ${f#"$tmp"/}" >&2
    tail -n 25 "$f" >&2
  done
  if alive "$ctld_pid"; then
    echo "---- squeue; sinfo" >&2
    "${sl[@]}" timeout 10 squeue >&2 || true
    "${sl[@]}" timeout 10 sinfo >&2 || true
  fi
}

on_exit() {
  local rc=$?
  trap - EXIT INT TERM HUP
  set +e
  if ((rc == kSkip && slurm_up)); then rc=1; fi  # a failure once Slurm is up
  if ((rc != 0 && rc != kSkip)); then show_logs; fi
  [[ -n $watchdog_pid ]] && kill -KILL "$watchdog_pid" 2> /dev/null &&
    wait "$watchdog_pid" 2> /dev/null
  for pid in "${background[@]}"; do kill -TERM "$pid" 2> /dev/null; done
  if alive "$ctld_pid" && [[ -n $("${sl[@]}" timeout 10 squeue -h 2> /dev/null) ]]; then
    "${sl[@]}" timeout 10 scancel --user="$(id -un)"
    for ((i = 0; i < 100; ++i)); do
      [[ -z $("${sl[@]}" timeout 10 squeue -h 2> /dev/null) ]] && break
      sleep 0.2
    done
  fi
  # The last job's slurmstepd may still be ending: stopped under it, slurmd
  # would leave it to init as a zombie.
  for ((i = 0; i < 50; ++i)); do
    stepd_running || break
    sleep 0.1
  done
  stop_pid "$slurmd_pid"
  stop_pid "$ctld_pid"
  kill_cluster_processes
  stop_pid "$munged_pid"
  for pid in "${background[@]}"; do wait "$pid" 2> /dev/null; done
  rm -rf "$tmp"
  case $rc in
    0) say "passed" ;;
    "$kSkip") ;;
    *) say "FAILED (exit $rc)" ;;
  esac
  exit "$rc"
}
trap on_exit EXIT
trap 'say "SIGINT"; exit 130' INT
trap 'say "SIGTERM"; exit 143' TERM
trap 'say "SIGHUP"; exit 129' HUP

# Should this script end without its EXIT trap (SIGKILL, e.g. from a test
# driver's timeout), the watchdog stops what it started.
(
  set +e
  trap '' INT TERM HUP
  while kill -0 $$ 2> /dev/null; do sleep 1; done
  while read -r pid; do kill -TERM "$pid" 2> /dev/null; done < "$tmp/pids"
  sleep 3
  while read -r pid; do kill -KILL "$pid" 2> /dev/null; done < "$tmp/pids"
  mapfile -t pids < <(cluster_processes)
  ((${#pids[@]} == 0)) || kill -KILL "${pids[@]}"
  rm -rf "$tmp"
) > /dev/null 2>&1 &
watchdog_pid=$!

# ----------------------------------------------------------------- starting

# Waits until `check` (a command) succeeds while the daemon `pid` runs.
# Returns 1, with the reason in $why, when the daemon exits or kStartTimeout
# passes first.
wait_up() {
  local name=$1 pid=$2
  shift 2
  local deadline=$((SECONDS + kStartTimeout))
  while ! "$@" > /dev/null 2>&1; do
    if ! alive "$pid"; then
      wait "$pid" 2> /dev/null && why="$name exited" || why="$name exited with status $?"
      return 1
    fi
    if ((SECONDS >= deadline)); then
      why="$name did not come up within $kStartTimeout s"
      return 1
    fi
    sleep 0.2
  done
}

# Skips, naming the daemon and showing its log.
skip_daemon() {
  local log=$1
  echo "---- last lines of $log" >&2
  tail -n 25 "$log" >&2 2> /dev/null || echo "(no log)" >&2
  skip "$why"
}

munge_works() { munge -n -S "$sock" | unmunge -S "$sock"; }

mungekey --create --keyfile="$tmp/munge/munge.key" > "$tmp/log/mungekey.out" 2>&1 ||
  { why="mungekey failed"; skip_daemon "$tmp/log/mungekey.out"; }
# In the foreground munged logs to stderr, not to a --log-file. It logs
# "Info: Unauthorized credential for client UID=0 GID=0" when slurmctld and
# slurmd start and at each job launch, as on working clusters elsewhere
# (dun/munge#120): the jobs run all the same.
munged --foreground --socket="$sock" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/run/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  < /dev/null > "$tmp/log/munged.out" 2>&1 &
munged_pid=$!
echo "$munged_pid" >> "$tmp/pids"
wait_up munged "$munged_pid" munge_works ||
  skip_daemon "$tmp/log/munged.out"
say "munged up ($sock)"

# TCP ports that no socket uses, below the ephemeral range so that no
# outgoing connection takes them meanwhile (a daemon that still finds its
# port taken is started again on others).
free_ports() {
  local -A used=()
  local f local_address rest low=32768 p n=0
  read -r low _ < /proc/sys/net/ipv4/ip_local_port_range 2> /dev/null || true
  ((low > 11000)) || low=32768
  for f in /proc/net/tcp /proc/net/tcp6; do
    [[ -r $f ]] || continue
    while read -r _ local_address rest; do
      if [[ $local_address == *:* ]]; then used[$((16#${local_address##*:}))]=1; fi
    done < <(tail -n +2 "$f")
  done
  while ((n < $1)); do
    p=$((10000 + RANDOM % (low - 10000)))
    [[ -z ${used[$p]:-} ]] || continue
    used[$p]=1
    echo "$p"
    n=$((n + 1))
  done
}

node=$(hostname -s)
readonly node
# The node's CPUs as slurmd sees them (slurmd -C: CPUs, boards, sockets,
# cores, threads), since a node with less than its configured resources is
# set INVAL; RealMemory below what it sees (90 %), which a memory balloon
# may lower a little. Memory is no consumable (CR_CPU).
node_line=$(slurmd -C 2> "$tmp/log/slurmd-C.err") ||
  { why="slurmd -C failed"; skip_daemon "$tmp/log/slurmd-C.err"; }
node_line=${node_line%%$'\n'*}
[[ $node_line == NodeName=* ]] ||
  { why="slurmd -C printed no NodeName line"; skip_daemon "$tmp/log/slurmd-C.err"; }
memory=${node_line##*RealMemory=}
memory=${memory%% *}
node_line=$(sed -e "s/^NodeName=[^ ]*/NodeName=$node/" \
  -e "s/RealMemory=[0-9]*/RealMemory=$((memory * 9 / 10))/" <<< "$node_line")

write_conf() {
  local user
  user=$(id -un)
  : > "$tmp/plugstack.conf"  # else the system's /etc/slurm/plugstack.conf
  cat > "$conf" << EOF
# A private single-node cluster for tests/slurm/slurm_sweep_test.sh.
ClusterName=coverwalk-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$1
SlurmdPort=$2
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$tmp/plugstack.conf
MailProg=/bin/true
# No cgroups, no accounting.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
# Cancelled jobs (only when the test fails) are killed 5 s after SIGTERM;
# job records are kept long after the jobs end, for scontrol.
KillWait=5
MinJobAge=3600
$node_line NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
}

ctld_ready() { [[ $("${sl[@]}" scontrol ping) == *"is UP"* ]]; }
node_idle() { [[ $("${sl[@]}" sinfo -h -n "$node" -o %T) == idle ]]; }
port_taken() { grep -q 'Address already in use' "$1" 2> /dev/null; }

for attempt in 1 2 3; do
  rm -rf "$tmp/state" "$tmp/spool"
  mkdir "$tmp/state" "$tmp/spool"
  rm -f "$tmp"/log/slurm*
  mapfile -t ports < <(free_ports 2)
  ctld_port=${ports[0]} slurmd_port=${ports[1]}
  write_conf "$ctld_port" "$slurmd_port"
  "${sl[@]}" slurmctld -D < /dev/null > "$tmp/log/slurmctld.out" 2>&1 &
  ctld_pid=$!
  echo "$ctld_pid" >> "$tmp/pids"
  if ! wait_up slurmctld "$ctld_pid" ctld_ready; then
    if port_taken "$tmp/log/slurmctld.log" && ((attempt < 3)); then
      say "slurmctld: port $ctld_port taken meanwhile; trying others"
      stop_pid "$ctld_pid"
      continue
    fi
    skip_daemon "$tmp/log/slurmctld.log"
  fi
  "${sl[@]}" slurmd -D -N "$node" < /dev/null > "$tmp/log/slurmd.out" 2>&1 &
  slurmd_pid=$!
  echo "$slurmd_pid" >> "$tmp/pids"
  if ! wait_up slurmd "$slurmd_pid" node_idle; then
    if port_taken "$tmp/log/slurmd.log" && ((attempt < 3)); then
      say "slurmd: port $slurmd_port taken meanwhile; trying others"
      stop_pid "$slurmd_pid"
      stop_pid "$ctld_pid"
      continue
    fi
    [[ $why == *"come up"* ]] && why="$why (node $node not idle: $("${sl[@]}" sinfo -h -n "$node" -o '%T %E' 2>&1))"
    skip_daemon "$tmp/log/slurmd.log"
  fi
  break
done
slurm_up=1
say "slurmctld (port $ctld_port) and slurmd (port $slurmd_port) up, node $node idle"

# ---------------------------------------------------------------- checking

fail() {
  echo "slurm_sweep_test: FAIL: $*" >&2
  exit 1
}

# Runs "$@" in the background (so that a signal reaches the traps at once),
# its stdout into file $1; waits for it; its exit status in $status.
run_waited() {
  local out=$1 pid
  shift
  "$@" > "$out" 2> "$out.err" &
  pid=$!
  background+=("$pid")
  status=0
  wait "$pid" || status=$?
}

# The job id sbatch --parsable printed into file $1 (waited for).
job_id_from() {
  local deadline=$((SECONDS + 60))
  until [[ -s $1 ]]; do
    ((SECONDS < deadline)) || fail "sbatch printed no job id: $(cat "$1.err")"
    sleep 0.1
  done
  local id
  id=$(head -n 1 "$1")
  echo "${id%%;*}"
}

# CSV file $1 without the columns named in $2 (comma-separated), one line
# "row R column=value" per field (quoted fields unquoted). Exits 3 naming a
# column of $2 the header lacks.
csv_fields() {
  awk -v drop="$2" -v file="$1" '
    function split_csv(line, out,   n, i, c, f, q) {
      n = 0; f = ""; q = 0
      for (i = 1; i <= length(line); i++) {
        c = substr(line, i, 1)
        if (q) {
          if (c == "\"") {
            if (substr(line, i + 1, 1) == "\"") { f = f c; i++ } else q = 0
          } else f = f c
        } else if (c == "\"") q = 1
        else if (c == ",") { out[++n] = f; f = "" }
        else f = f c
      }
      out[++n] = f
      return n
    }
    NR == 1 {
      columns = split_csv($0, header)
      n = split(drop, d, ",")
      for (i = 1; i <= n; i++) want[d[i]] = 1
      for (i = 1; i <= columns; i++) if (header[i] in want) { skip[i] = 1; seen[header[i]] = 1 }
      for (k in want) if (!(k in seen)) {
        print file ": no column " k " (left out of the comparison)" > "/dev/stderr"
        exit 3
      }
      next
    }
    {
      n = split_csv($0, field)
      if (n != columns) { print file ": row " NR - 1 " has " n " fields, the header " columns > "/dev/stderr"; exit 3 }
      for (i = 1; i <= n; i++) if (!(i in skip)) print "row " NR - 1 " " header[i] "=" field[i]
    }' "$1"
}

# Compares the reports of sweep folders $1 (Slurm) and $2 (local).
compare_reports() {
  local file drop
  for file in results.csv summary.csv; do
    [[ $file == results.csv ]] && drop=$kResultsTimeColumns || drop=$kSummaryTimeColumns
    [[ -s $1/$file && -s $2/$file ]] || fail "no $file in $1 or $2"
    [[ $(head -n 1 "$1/$file") == "$(head -n 1 "$2/$file")" ]] ||
      fail "$file: the headers differ: $(head -n 1 "$1/$file") | $(head -n 1 "$2/$file")"
    csv_fields "$1/$file" "$drop" > "$tmp/a.fields" || fail "cannot read $1/$file"
    csv_fields "$2/$file" "$drop" > "$tmp/b.fields" || fail "cannot read $2/$file"
    diff "$tmp/a.fields" "$tmp/b.fields" >&2 ||
      fail "$file: the Slurm run (<) and the local run (>) differ"
  done
}

# The cells, in index order (the sweep's own listing).
mapfile -t cells < <("$coverwalk" sweep "$sweep" --list | cut -d ' ' -f 1)
((${#cells[@]} == 6)) || fail "expected 6 cells in $sweep, --list gave ${#cells[@]}"
readonly run_dir=$tmp/sweep

# Lines "cell <id>" of the sweep's progress lines in task output file $1,
# with the outcome: "<id> ok".
cell_lines() {
  sed -n 's/^\[[0-9]*\/[0-9]*\] cell \([0-9]*\) (.*): \([a-zA-Z]*\).*/\1 \2/p' "$1"
}

# Checks array job $1's records: tasks $2 (space-separated ids) each
# COMPLETED with exit code 0:0, and none else.
check_task_records() {
  local records ids
  records=$("${sl[@]}" scontrol -o show job "$1") || fail "scontrol show job $1 failed"
  ids=$(grep -o 'ArrayTaskId=[^ ]*' <<< "$records" | cut -d= -f2 | sort -n | xargs)
  [[ $ids == "$2" ]] || fail "job $1: tasks [$ids], expected [$2]: $records"
  while read -r line; do
    [[ $line == *" JobState=COMPLETED "* && $line == *" ExitCode=0:0 "* ]] ||
      fail "job $1: a task did not complete with exit code 0: $line"
  done <<< "$records"
}

attempts() { grep -c '^# coverwalk sweep: attempt ' "$run_dir/cells/$1/log.txt" || true; }

cd "$tmp/submit"  # the template's --output and the jobs' folder
# The template asks 2 CPUs and 4G per task: 1 CPU here, so that two shards
# run at once (into the one folder) on a 2-core machine, and 100M, so that
# the test runs on small machines (memory is not a consumable with CR_CPU,
# but a job still needs a node that has it).
readonly resources=(--cpus-per-task=1 --mem=100M)
job_env=(SWEEP="$sweep" DIR="$run_dir" COVERWALK="$coverwalk")

# 1. The array with --wait, and the merge job that depends on it.
say "submitting $kShards shards of ${#cells[@]} cells and the dependent merge"
"${sl[@]}" "${job_env[@]}" timeout "$kJobTimeout" sbatch --parsable --wait \
  --array=0-$((kShards - 1)) "${resources[@]}" "$template" \
  > "$tmp/array.sbatch" 2> "$tmp/array.sbatch.err" &
array_waiter=$!
background+=("$array_waiter")
jid=$(job_id_from "$tmp/array.sbatch")
merge_command=$(printf '%q ' "$coverwalk" sweep "$sweep" --out "$run_dir" --merge)
run_waited "$tmp/merge.sbatch" "${sl[@]}" timeout "$kJobTimeout" sbatch --parsable --wait \
  --dependency=afterany:"$jid" --output=coverwalk-merge-%j.out "${resources[@]}" \
  --wrap "$merge_command"
merge_status=$status
array_status=0
wait "$array_waiter" || array_status=$?
((array_status == 0)) ||
  fail "sbatch --wait of the array exited $array_status: $(cat "$tmp/array.sbatch.err")"
((merge_status == 0)) ||
  fail "sbatch --wait of the merge job exited $merge_status: $(cat "$tmp/merge.sbatch.err")"
merge_jid=$(job_id_from "$tmp/merge.sbatch")
say "array job $jid and merge job $merge_jid done"

check_task_records "$jid" "$(seq -s ' ' 0 $((kShards - 1)))"
merge_record=$("${sl[@]}" scontrol -o show job "$merge_jid")
[[ $merge_record == *" JobState=COMPLETED "* && $merge_record == *" ExitCode=0:0 "* ]] ||
  fail "the merge job did not complete with exit code 0: $merge_record"
# afterany held: the merge started when the last task had ended.
merge_start=$(grep -o ' StartTime=[^ ]*' <<< "$merge_record" | cut -d= -f2)
last_end=$("${sl[@]}" scontrol -o show job "$jid" | grep -o ' EndTime=[^ ]*' | cut -d= -f2 | sort | tail -n 1)
[[ ! $merge_start < $last_end ]] ||
  fail "the merge job started at $merge_start, before the last task ended ($last_end)"
grep -qx "sweep: ${#cells[@]} cells: ${#cells[@]} ok, 0 failed, 0 missing; $run_dir/results.csv" \
  "coverwalk-merge-$merge_jid.out" ||
  fail "the merge job's output: $(cat "coverwalk-merge-$merge_jid.out")"

# Every cell exactly once, in its own shard.
outputs=(coverwalk-sweep-"$jid"_*.out)
((${#outputs[@]} == kShards)) ||
  fail "expected $kShards task output files, found: ${outputs[*]}"
: > "$tmp/ran"
for ((i = 0; i < kShards; ++i)); do
  out=coverwalk-sweep-${jid}_$i.out
  [[ -f $out ]] || fail "no output file $out for task $i"
  expected="sweep_array.sbatch: shard $i/$kShards of $sweep into $run_dir with $coverwalk"
  [[ $(head -n 1 "$out") == "$expected" ]] ||
    fail "$out: first line $(head -n 1 "$out"), expected $expected"
  mine=0
  for ((k = i; k < ${#cells[@]}; k += kShards)); do mine=$((mine + 1)); done
  grep -qF "sweep: shard $i/$kShards: $mine cells run, 0 failed, 0 already done;" "$out" ||
    fail "$out: not the $mine cells of shard $i run: $(cat "$out")"
  while read -r id outcome; do
    [[ $outcome == ok ]] || fail "$out: cell $id: $outcome"
    k=$((10#$id))
    ((k % kShards == i)) || fail "$out: cell $id ran in shard $i, its shard is $((k % kShards))"
    echo "$id" >> "$tmp/ran"
  done < <(cell_lines "$out")
done
[[ $(sort "$tmp/ran" | xargs) == "${cells[*]}" ]] ||
  fail "cells run by the tasks: $(sort "$tmp/ran" | xargs), expected each of ${cells[*]} once"
found=("$run_dir"/cells/*)
found=("${found[@]##*/}")
[[ "${found[*]}" == "${cells[*]}" ]] ||
  fail "$run_dir/cells holds ${found[*]}, expected ${cells[*]}"
for id in "${cells[@]}"; do
  [[ -s $run_dir/cells/$id/summary.json ]] || fail "cell $id: no summary.json"
  [[ $(attempts "$id") == 1 ]] || fail "cell $id: $(attempts "$id") attempts in its log.txt"
done

# The same as a local sweep.
"$coverwalk" sweep "$sweep" --out "$tmp/local" --quiet > "$tmp/local.out" 2>&1 ||
  fail "the local sweep failed: $(cat "$tmp/local.out")"
compare_reports "$run_dir" "$tmp/local"
say "every cell ran once in its shard; results.csv and summary.csv equal the local sweep's"

# 3. A lost cell (as when its task was pre-empted before it reached the
# cell), then shard 1 of 4 resubmitted alone.
lost=${cells[1]}
rm -r "$run_dir/cells/$lost"
status=0
"$coverwalk" sweep "$sweep" --out "$run_dir" --merge > "$tmp/merge.out" 2>&1 || status=$?
if ((status != 4)) || ! grep -qF "5 ok, 0 failed, 1 missing" "$tmp/merge.out"; then
  fail "a merge without cell $lost exited $status: $(cat "$tmp/merge.out")"
fi

run_waited "$tmp/bad.sbatch" "${sl[@]}" "${job_env[@]}" timeout "$kJobTimeout" \
  sbatch --parsable --wait --array=1 "${resources[@]}" "$template"
((status == 2)) || fail "--array=1 without SHARDS: sbatch --wait exited $status, expected 2"
bad_jid=$(job_id_from "$tmp/bad.sbatch")
grep -qF "this array's 1 tasks run from 1 to 1, not 0 to 0" "coverwalk-sweep-${bad_jid}_1.out" ||
  fail "--array=1 without SHARDS: $(cat "coverwalk-sweep-${bad_jid}_1.out")"
[[ ! -e $run_dir/cells/$lost ]] || fail "--array=1 without SHARDS ran cell $lost"

run_waited "$tmp/again.sbatch" "${sl[@]}" "${job_env[@]}" SHARDS="$kShards" \
  timeout "$kJobTimeout" sbatch --parsable --wait --array=1 "${resources[@]}" "$template"
((status == 0)) ||
  fail "SHARDS=$kShards --array=1: sbatch --wait exited $status: $(cat "$tmp/again.sbatch.err")"
again_jid=$(job_id_from "$tmp/again.sbatch")
check_task_records "$again_jid" 1
out=coverwalk-sweep-${again_jid}_1.out
grep -qF "sweep: shard 1/$kShards: 1 cells run, 0 failed, 1 already done;" "$out" ||
  fail "$out: not 1 cell run and 1 done: $(cat "$out")"
[[ $(cell_lines "$out") == "$lost ok" ]] ||
  fail "$out: ran $(cell_lines "$out" | xargs), expected $lost"
for id in "${cells[@]}"; do
  [[ $(attempts "$id") == 1 ]] || fail "cell $id: $(attempts "$id") attempts in its log.txt"
done
"$coverwalk" sweep "$sweep" --out "$run_dir" --merge > "$tmp/merge.out" 2>&1 ||
  fail "the merge after the resubmission failed: $(cat "$tmp/merge.out")"
compare_reports "$run_dir" "$tmp/local"
say "--array=1 without SHARDS refused; SHARDS=$kShards --array=1 ran only the lost cell; same results"
