#!/usr/bin/env bash
# gather_seeds.sh OUT_DIR SEED_WRITER [SHARED_DIR]: the seed corpora of the
# harnesses, OUT_DIR/<harness>/, rebuilt from scratch: the committed seeds
# (tests/fuzz/seeds/<harness>/), the regressions (tests/data/regressions/
# <harness>/), the fixtures of tests/data and the configs that fit each
# format, the small files of SHARED_DIR/meshes (default ../shared next to
# the checkout), and what SEED_WRITER (fuzz_seed_writer) writes. Files above
# the harness's -max_len (fuzz.sh: 64 KiB for meshes and graphs, 16 KiB for
# text) are left out. The fuzz preset's build runs this (target
# fuzz_seeds); the corpora fuzz.sh grows live beside them, not in git.
set -euo pipefail
out=${1:?usage: gather_seeds.sh OUT_DIR SEED_WRITER [SHARED_DIR]}
writer=${2:?usage: gather_seeds.sh OUT_DIR SEED_WRITER [SHARED_DIR]}
src=$(cd "$(dirname "$0")/../.." && pwd)
shared=${3:-$src/../shared}

rm -rf "$out"
mkdir -p "$out"
"$writer" "$out" "$shared/meshes"

# copy HARNESS MAX_BYTES FILE... (missing files and globs matching nothing
# are skipped)
copy() {
  local harness=$1 max=$2
  shift 2
  mkdir -p "$out/$harness"
  local f
  for f in "$@"; do
    [ -f "$f" ] || continue
    [ "$(stat -c %s "$f")" -le "$max" ] || continue
    cp "$f" "$out/$harness/"
  done
}

text=16384
binary=65536
shopt -s nullglob
for h in "$src"/tests/fuzz/seeds/* "$src"/tests/data/regressions/*; do
  [ -d "$h" ] || continue
  name=$(basename "$h")
  case $name in mesh_*|coverage_graph_*) max=$binary ;; *) max=$text ;; esac
  copy "$name" "$max" "$h"/*
done
copy experiment_config_fuzzer $text "$src"/configs/*.yaml
copy plan_summary_fuzzer $text "$src"/tests/data/json_reference/*.json
copy mesh_stl_fuzzer $binary "$src"/tests/data/*.stl "$shared"/meshes/*.stl
copy mesh_obj_fuzzer $binary "$src"/tests/data/*.obj "$shared"/meshes/*.obj
copy mesh_ply_fuzzer $binary "$src"/tests/data/*.ply "$shared"/meshes/*.ply
copy mesh_off_fuzzer $binary "$src"/tests/data/*.off "$shared"/meshes/*.off
for h in "$out"/*/; do
  echo "seeds: $(basename "$h"): $(find "$h" -type f | wc -l) files"
done
