#!/usr/bin/env bash
# Whole-run benchmark of the postman solvers (issue 3/4): builds the graph of
# each Table I structure (seed 1 unless given) with `coverwalk build-graph`,
# then runs bench_postman on all of them: IP (1) and the exact model by our
# branch-and-cut with Clp and Ipopt, and CBC on the same IP (1), in one run.
#
#   experiments/bench/bench_postman.sh [time limit s=60] [seed=1] [build=build]
#                                      [--skip-ipopt]
set -euo pipefail
cd "$(dirname "$0")/../.."
limit=${1:-60}
seed=${2:-1}
build=${3:-build}
extra=${4:-}
bin=$build/experiments/coverwalk
bench=$build/experiments/bench/bench_postman
for b in "$bin" "$bench"; do
  [ -x "$b" ] || { echo "error: $b not built (cmake --build --preset release)" >&2; exit 2; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
graphs=()
for c in cubes sphere propeller tubes ship_stern; do
  "$bin" build-graph "configs/$c.yaml" --seed "$seed" --quiet --out "$tmp/$c.cwg" >/dev/null
  graphs+=("$tmp/$c.cwg")
done
"$bench" --time-limit "$limit" $extra "${graphs[@]}" 2>/dev/null
