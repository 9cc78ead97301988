#!/usr/bin/env bash
# Runs every libFuzzer harness of tests/fuzz for a given time and prints,
# per harness: seconds, executions, exec/s, coverage (libFuzzer's cov:
# edges and ft: features at the end), corpus size, and the crashes found
# (crash-, leak-, timeout-, oom- files written in this run).
#
#   experiments/bench/fuzz.sh [seconds per harness = 60] [build = build-fuzz]
#
# Builds nothing: run `cmake --workflow --preset fuzz` first (or
# `cmake --build --preset fuzz` after a change). Per harness H, in BUILD/fuzz/:
#   seeds/H/      seed corpus (rebuilt by the build, target fuzz_seeds)
#   corpus/H/     the corpus the runs grow (kept between runs, not in git)
#   artifacts/H/  inputs that failed; copy one to tests/data/regressions/H/
#                 once the bug is fixed (the replay tests run it)
#   logs/H.log    libFuzzer's output of the last run
# Limits: -max_len 64 KiB for meshes and .cwg graphs, 16 KiB for text
# formats; -rss_limit_mb=2048 (also the largest single allocation),
# -timeout=10 s per input. Leaks inside assimp are suppressed
# (tests/sanitizers/lsan.supp says why, with a test). Harnesses run COVERWALK_FUZZ_JOBS at a time
# (default 2: the machines have 2 cores); COVERWALK_FUZZ_ONLY="h1 h2" runs
# only the harnesses named; COVERWALK_FUZZ_SEED=N fixes libFuzzer's random
# seed (-seed=N; default: a new one each run), so that a run on the same
# corpus tries the same inputs in the same order (CI uses 1). Exit status 1 when any harness
# found a crash, leak, hang or out-of-memory input, 2 when nothing is built.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
build=${2:-build-fuzz}
jobs=${COVERWALK_FUZZ_JOBS:-2}
seed_flag=()
if [ -n "${COVERWALK_FUZZ_SEED:-}" ]; then
  [[ $COVERWALK_FUZZ_SEED =~ ^[0-9]+$ && $COVERWALK_FUZZ_SEED -gt 0 ]] || {
    echo "error: COVERWALK_FUZZ_SEED must be a positive integer," \
         "got '$COVERWALK_FUZZ_SEED'" >&2; exit 2; }
  seed_flag=(-seed="$COVERWALK_FUZZ_SEED")
fi
[[ $seconds =~ ^[0-9]+$ && $seconds -gt 0 ]] || {
  echo "error: seconds must be a positive integer, got '$seconds'" >&2; exit 2; }

harnesses=()
for bin in "$build"/tests/fuzz/*_fuzzer; do
  [ -x "$bin" ] || continue
  name=$(basename "$bin")
  if [ -n "${COVERWALK_FUZZ_ONLY:-}" ] && [[ " $COVERWALK_FUZZ_ONLY " != *" $name "* ]]; then
    continue
  fi
  harnesses+=("$name")
done
if [ ${#harnesses[@]} -eq 0 ] || [ ! -d "$build/fuzz/seeds" ]; then
  echo "error: no fuzz harnesses or seeds in $build/; build them first:" \
       "cmake --workflow --preset fuzz" >&2
  exit 2
fi

fuzz=$build/fuzz
mkdir -p "$fuzz/logs"
stamp=$(mktemp)
trap 'rm -f "$stamp"' EXIT

run() {
  local h=$1 max_len=16384
  case $h in mesh_*|coverage_graph_*) max_len=65536 ;; esac
  mkdir -p "$fuzz/corpus/$h" "$fuzz/artifacts/$h" "$fuzz/seeds/$h"
  local start end
  start=$(date +%s.%N)
  # libFuzzer's exit status is checked through the artifacts and the log.
  # A 32 MiB quarantine (default 256) still holds far more than one input
  # frees, and keeps ASan from touching fresh pages on every run (page
  # faults are slow on these VMs: 1.6x the executions on the text formats).
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:quarantine_size_mb=32} \
  LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizers/lsan.supp} \
  UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1} \
    "$build/tests/fuzz/$h" "$fuzz/corpus/$h" "$fuzz/seeds/$h" \
      -max_total_time="$seconds" -print_final_stats=1 -max_len="$max_len" \
      -rss_limit_mb=2048 -timeout=10 -artifact_prefix="$fuzz/artifacts/$h/" \
      "${seed_flag[@]}" \
      >"$fuzz/logs/$h.log" 2>&1 || true
  end=$(date +%s.%N)
  awk -v s="$start" -v e="$end" 'BEGIN { printf "%.1f\n", e - s }' \
    >"$fuzz/logs/$h.seconds"
}

for h in "${harnesses[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  echo "fuzz: $h for ${seconds} s" >&2
  run "$h" &
done
wait

status=0
printf '| %-26s | %7s | %12s | %8s | %6s | %7s | %6s | %7s |\n' \
  harness seconds executions exec/s cov ft corpus crashes
printf '|%s|%s|%s|%s|%s|%s|%s|%s|\n' \
  ---------------------------- ---------: -------------: ---------: \
  -------: --------: -------: --------:
for h in "${harnesses[@]}"; do
  log=$fuzz/logs/$h.log
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  # The last status line (#N ... cov: C ft: F ...).
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  secs=$(cat "$fuzz/logs/$h.seconds")
  rate=$(awk -v n="${execs:-0}" -v s="$secs" 'BEGIN { printf "%.0f", (s > 0 ? n / s : 0) }')
  corpus=$(find "$fuzz/corpus/$h" -type f | wc -l)
  crashes=$(find "$fuzz/artifacts/$h" -type f -newer "$stamp" \
              \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
                 -o -name 'oom-*' \) | wc -l)
  [ -n "$execs" ] || crashes=$((crashes > 0 ? crashes : 1))  # died early
  printf '| %-26s | %7s | %12s | %8s | %6s | %7s | %6s | %7s |\n' \
    "$h" "$secs" "${execs:-?}" "$rate" "${cov:-?}" "${ft:-?}" "$corpus" "$crashes"
  if [ "$crashes" -gt 0 ]; then
    status=1
    echo "  $h: see $log and $fuzz/artifacts/$h/" >&2
  fi
done
exit $status
