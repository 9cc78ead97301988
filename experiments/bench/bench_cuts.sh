#!/usr/bin/env bash
# Benchmark for the cut work of the exact solver (issue 10): generates the
# geometric roadmap-like instance (seed 1: 1000 nodes, ~40k arcs, 3000
# targets) and 10 undirected rural postman instances (seeds 1-10, 50-150
# nodes) with generate_instance, then runs bench_postman on them with Clp:
# IP (1) ours vs CBC, the exact model ours, and on the RPP instances CBC's
# compact exact model as a reference optimum when it finishes in the limit.
# Per solve: root LP bound, root bound after cuts, final bound, cost,
# status, seconds, nodes; per instance the IP (1) ratio ours / CBC.
#
#   experiments/bench/bench_cuts.sh [time limit s=60] [build=build]
#
# Every solve (ours and CBC) stops at the time limit; the worst case is
# about 4 x 11 x limit seconds.
set -euo pipefail
cd "$(dirname "$0")/../.."
limit=${1:-60}
build=${2:-build}
gen=$build/experiments/bench/generate_instance
bench=$build/experiments/bench/bench_postman
for b in "$gen" "$bench"; do
  [ -x "$b" ] || { echo "error: $b not built (cmake --build --preset release --target generate_instance bench_postman)" >&2; exit 2; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$gen" --kind geometric --seed 1 --out "$tmp/geometric_1.txt"
rpp=()
for seed in 1 2 3 4 5 6 7 8 9 10; do
  "$gen" --kind rpp --seed "$seed" --out "$tmp/rpp_$seed.txt"
  rpp+=("$tmp/rpp_$seed.txt")
done
echo "time limit per solve: $limit s"
"$bench" --time-limit "$limit" --skip-ipopt "$tmp/geometric_1.txt" 2>/dev/null
"$bench" --time-limit "$limit" --skip-ipopt --cbc-exact "${rpp[@]}" 2>/dev/null
