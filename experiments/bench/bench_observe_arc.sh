#!/usr/bin/env bash
# The arc-observation kernel benchmark, repeated: runs bench_observe_arc
# several times and prints each run's ratio of kernel rays/s to raw Embree
# rays/s (both measured in the same run), then the median, min and max per
# structure. On a shared machine one run can land on a noisy moment; the
# median over runs is the figure to quote.
#
#   experiments/bench/bench_observe_arc.sh [runs=7] [build dir=build] [min time s=0.5]
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${1:-7}
bin=${2:-build}/experiments/bench/bench_observe_arc
min_time=${3:-0.5}
[ -x "$bin" ] || { echo "error: $bin not built (cmake --build --preset release --target bench_observe_arc)" >&2; exit 2; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT

for run in $(seq 1 "$runs"); do
  "$bin" --benchmark_min_time="$min_time" --benchmark_color=false 2>&1 |
    sed 's/\x1b\[[0-9;]*m//g' > "$out.run"
  grep '^answers' "$out.run" | sed "s/^/run $run: /" >&2
  awk -v run="$run" '/^ratio /{print run, $2, $(NF-3)}' "$out.run" | tee -a "$out"
done
rm -f "$out.run"
echo "structure runs median min max (kernel rays/s over raw rays/s; goal >= 0.5)"
for structure in $(awk '{print $2}' "$out" | sort -u); do
  awk -v s="$structure" '$2==s{print $3}' "$out" | sort -g |
    awk -v s="$structure" '{a[NR]=$1} END {m=(NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2;
      printf "%s %d %.3f %.3f %.3f\n", s, NR, m, a[1], a[NR]}'
done
