#!/usr/bin/env bash
# The exact mode on one structure over seeds 1..N (issue 10's ship stern
# goal: median gap <= 1% within 60 s): builds each seed's coverage graph once
# (`coverwalk build-graph`, kept in OUT), then runs `coverwalk solve --mode
# exact` on it and prints one line per seed (walk, bound, gap, root bound,
# nodes) and the median gap. Extra arguments go to `solve` (e.g. --set
# solver.back_cuts=false).
#
#   experiments/bench/bench_exact_seeds.sh [config=configs/ship_stern.yaml]
#       [seeds=5] [time limit s=60] [solve args...]
#
# Environment: BUILD (default build) is the build folder, OUT (default
# BUILD/bench_exact_seeds) where graphs and results go, THREADS (default 2).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${BUILD:-$here/../../build}
config=${1:-$here/../../configs/ship_stern.yaml}
seeds=${2:-5}
limit=${3:-60}
shift $(( $# < 3 ? $# : 3 ))
bin=$build/experiments/coverwalk
[ -x "$bin" ] || { echo "error: $bin not built (cmake --build --preset release)" >&2; exit 2; }
[ -f "$config" ] || { echo "error: $config: no such config" >&2; exit 2; }
out=${OUT:-$build/bench_exact_seeds}
name=$(basename "$config" .yaml)
mkdir -p "$out"
for s in $(seq 1 "$seeds"); do
  graph="$out/${name}_$s.cwg"
  [ -f "$graph" ] || "$bin" build-graph "$config" --seed "$s" --quiet --out "$graph"
  "$bin" solve "$graph" --mode exact --time-limit "$limit" \
    --threads "${THREADS:-2}" --out "$out/${name}_$s" --quiet "$@" > /dev/null
done
python3 - "$out" "$name" "$seeds" <<'PY'
import json, statistics, sys
out, name, seeds = sys.argv[1], sys.argv[2], int(sys.argv[3])
gaps = []
print(f"{'seed':>4} {'status':>10} {'walk':>10} {'bound':>10} {'gap %':>7} {'root':>10} {'nodes':>6} {'s':>6}")
for s in range(1, seeds + 1):
    e = json.load(open(f"{out}/{name}_{s}/summary.json"))["exact"]
    gaps.append(100 * e["gap"])
    root = e["search"]["root_bound"]  # null when no root LP was solved
    root = "-" if root is None else f"{root:.2f}"
    print(f"{s:>4} {e['status']:>10} {e['cost']:>10.2f} {e['bound']:>10.2f} "
          f"{100 * e['gap']:>7.3f} {root:>10} "
          f"{e['search']['nodes']:>6} {e['seconds']:>6.1f}")
print(f"median gap {statistics.median(gaps):.3f}%")
PY
