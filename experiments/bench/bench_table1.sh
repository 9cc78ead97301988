#!/usr/bin/env bash
# Table I of the paper, reproduced: `coverwalk plan` on the four structures of
# Table I (propeller, sphere, tubes, ship stern) for seeds 1..N, then
# `coverwalk table` prints medians over the seeds beside the paper's values,
# with the ratios ours / paper for times and path lengths. The plan folders
# stay in OUT for `coverwalk plot` and inspection.
#
#   experiments/bench/bench_table1.sh [seeds=5] [out=build/bench_table1]
#                                     [build=build] [extra plan args...]
# e.g. experiments/bench/bench_table1.sh 5 build/t1 build --set solver.time_limit=60
set -euo pipefail
cd "$(dirname "$0")/../.."
seeds=${1:-5}
out=${2:-build/bench_table1}
build=${3:-build}
shift $(( $# < 3 ? $# : 3 ))
bin=$build/experiments/coverwalk
[ -x "$bin" ] || { echo "error: $bin not built (cmake --build --preset release)" >&2; exit 2; }
mkdir -p "$out"
runs=()
for c in propeller sphere tubes ship_stern; do
  for s in $(seq 1 "$seeds"); do
    dir="$out/$c/seed$s"
    echo "plan $c seed $s -> $dir" >&2
    "$bin" plan "configs/$c.yaml" --seed "$s" --out "$dir" --no-figures --quiet "$@" >/dev/null
    runs+=("$dir")
  done
done
"$bin" table "${runs[@]}" --format markdown
