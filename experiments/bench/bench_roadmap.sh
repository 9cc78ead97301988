#!/usr/bin/env bash
# Whole-run benchmark of the roadmap (issue 2/4): builds the graph of each
# Table I structure for several seeds with `coverwalk build-graph` and prints
# the medians beside the paper's values (Englot & Hover 2010, Table I; the
# cubes are not in the table). Times are wall-clock on this machine; the
# paper's are from its 2010 machine, so read the ratios as orders of
# magnitude, not as a controlled comparison.
#
#   experiments/bench/bench_roadmap.sh [seeds=5] [build dir=build]
set -euo pipefail
cd "$(dirname "$0")/../.."
seeds=${1:-5}
bin=${2:-build}/experiments/coverwalk
[ -x "$bin" ] || { echo "error: $bin not built (cmake --build --preset release)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# name config paper: nodes triangles graph-nodes graph-edges t95 t100
rows=(
  "Propeller propeller 1922 712 194 806 32 62"
  "Sphere sphere 482 960 785 6014 70 108"
  "Tubes tubes 1280 2562 585 2786 56 142"
  "Ship ship_stern 3771 2460 958 4078 187 2792"
  "Cubes cubes - - - - - -"
)

median() { sort -g | awk '{a[NR]=$1} END {if (NR==0) print "-"; else if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }
field() { grep -E "^  $1 " "$2" | sed -E "s/^  $1 +//" | awk '{print $1}'; }

printf '| structure | seeds | structure nodes (paper) | triangles (paper) | graph nodes (paper) | graph edges (paper) | 95%% time s (paper) | 100%% time s (paper) | coverage | 100%% time ratio to paper |\n'
printf '|---|---|---|---|---|---|---|---|---|---|\n'
for row in "${rows[@]}"; do
  read -r name config p_nodes p_tris p_gn p_ge p_t95 p_t100 <<<"$row"
  : >"$tmp/gn"; : >"$tmp/ge"; : >"$tmp/t95"; : >"$tmp/t100"; : >"$tmp/cov"
  for seed in $(seq 1 "$seeds"); do
    out="$tmp/$config.$seed.txt"
    "$bin" build-graph "configs/$config.yaml" --seed "$seed" --quiet \
      --out "$tmp/$config.$seed.cwg" >"$out"
    field "Graph nodes" "$out" >>"$tmp/gn"
    field "Graph edges" "$out" >>"$tmp/ge"
    field "95% coverage time \[s\]" "$out" >>"$tmp/t95"
    field "100% coverage time \[s\]" "$out" >>"$tmp/t100"
    field "Coverage" "$out" >>"$tmp/cov"
    nodes=$(field "Structure nodes" "$out")
    tris=$(field "Structure triangles" "$out")
  done
  t100=$(grep -v "not" "$tmp/t100" | median)
  ratio="-"
  if [ "$p_t100" != "-" ] && [ "$t100" != "-" ]; then
    ratio=$(awk -v a="$t100" -v b="$p_t100" 'BEGIN {printf "%.5f", a / b}')
  fi
  printf '| %s | %s | %s (%s) | %s (%s) | %s (%s) | %s (%s) | %s (%s) | %s (%s) | %s%% min | %s |\n' \
    "$name" "$seeds" "$nodes" "$p_nodes" "$tris" "$p_tris" \
    "$(median <"$tmp/gn")" "$p_gn" "$(median <"$tmp/ge")" "$p_ge" \
    "$(median <"$tmp/t95")" "$p_t95" "$t100" "$p_t100" \
    "$(sed 's/%//' "$tmp/cov" | sort -g | head -1)" "$ratio"
done
