#!/usr/bin/env bash
# The exact mode on rural postman instances of the literature (issue 10):
# converts every file given (undirected Christofides/ALBAIDA files, directed
# Campos files; rpp_to_instance.py picks the format) and solves each with
# `coverwalk solve --mode exact --threads 1`, one after the other. Prints one
# line per instance: name, status, cost, bound, root bound after cuts,
# branch-and-bound nodes, seconds. Compare the costs with the published
# optima by hand (the files and their optima are not part of the repository).
#
#   experiments/bench/bench_rpp_literature.sh [time limit s=60] FILE...
#   e.g. experiments/bench/bench_rpp_literature.sh 60 ../shared/eval/rpp/*/*
#
# Environment: BUILD (default build) is the build folder.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${BUILD:-$here/../../build}
limit=60
if [[ $# -gt 0 && $1 =~ ^[0-9.]+$ ]]; then limit=$1; shift; fi
[[ $# -gt 0 ]] || { echo "usage: $0 [time limit s] FILE..." >&2; exit 2; }
coverwalk=$build/experiments/coverwalk
[ -x "$coverwalk" ] || { echo "error: $coverwalk not built (cmake --build --preset release)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 "$here/rpp_to_instance.py" --format auto --out-dir "$tmp/in" "$@"
printf '%-16s %-10s %12s %12s %12s %7s %8s\n' instance status cost bound root nodes seconds
for f in "$@"; do
  name=$(basename "$f")
  "$coverwalk" solve "$tmp/in/$name.txt" -o "$tmp/out/$name" --mode exact \
    --time-limit "$limit" --threads 1 --quiet >/dev/null
  python3 - "$name" "$tmp/out/$name/summary.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[2]))["exact"]
s = e["search"]
print("%-16s %-10s %12.6g %12.6g %12.6g %7d %8.2f" % (
    sys.argv[1], e["status"], e["cost"], e["bound"], s["root_bound"],
    s["nodes"], e["seconds"]))
PY
done
