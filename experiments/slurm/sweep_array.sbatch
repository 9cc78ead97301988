#!/bin/bash
# A `coverwalk sweep` as a Slurm job array: one array task per shard, all
# writing into one sweep folder on a shared file system. Cells are
# independent and a cell is done iff DIR/cells/<id>/summary.json exists, so
# a task that is pre-empted or times out can simply be resubmitted: it reruns
# only its unfinished cells. Submit from the checkout (or anywhere, with
# coverwalk on PATH or COVERWALK set):
#
#   SWEEP=experiments/sweeps/my_sweep.yaml DIR=/scratch/$USER/my_sweep \
#     sbatch --array=0-15 experiments/slurm/sweep_array.sbatch
#
# The binary, found as the README says: $COVERWALK when set, else coverwalk
# on PATH (after `cmake --install build`: /usr/local/bin by default), else
# the build tree's build/experiments/coverwalk in the folder sbatch was run
# from ($SLURM_SUBMIT_DIR: Slurm runs a copy of this script, whose own path
# does not lead back to the checkout). The task's first line names it.
#
# Shard i of N runs the cells with index % N == i, i counted from 0 (see
# `coverwalk sweep SWEEP --list --shard i/N`). --array must start at 0 and be
# contiguous: SLURM_ARRAY_TASK_COUNT is then N. Check the sweep first (every
# cell's config overrides are validated, as every task does before it runs
# anything):
#   coverwalk sweep "$SWEEP" --list
#
# When every task has finished, write results.csv, summary.md, summary.csv
# (exit 4 while some cells failed or are missing):
#   coverwalk sweep "$SWEEP" --out "$DIR" --merge
# e.g. as a dependent job:
#   jid=$(sbatch --parsable --array=0-15 experiments/slurm/sweep_array.sbatch)
#   sbatch --dependency=afterany:$jid --wrap \
#     "coverwalk sweep $SWEEP --out $DIR --merge"
#
# Without Slurm, the same shards with GNU parallel (N = 8 here, on this
# machine or, with --sshloginfile, on many sharing DIR), then the merge:
#   parallel -j 8 coverwalk sweep "$SWEEP" --out "$DIR" --shard {}/8 --quiet \
#     ::: $(seq 0 7) && coverwalk sweep "$SWEEP" --out "$DIR" --merge
# (shards run into separate folders instead: --out MERGED --merge DIR0 DIR1 ...)
#
#SBATCH --job-name=coverwalk-sweep
#SBATCH --output=coverwalk-sweep-%A_%a.out
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=04:00:00

set -euo pipefail

: "${SWEEP:?set SWEEP to the sweep file}"
: "${DIR:?set DIR to the sweep folder (shared by every task)}"
: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=0-<N-1> (N shards)}"
: "${SLURM_ARRAY_TASK_COUNT:?submit as a job array: sbatch --array=0-<N-1> (N shards)}"

if [[ -z "${COVERWALK:-}" ]]; then
  COVERWALK=$(command -v coverwalk || true)
  COVERWALK=${COVERWALK:-${SLURM_SUBMIT_DIR:-$PWD}/build/experiments/coverwalk}
fi
if ! command -v "$COVERWALK" > /dev/null; then
  echo "sweep_array.sbatch: no coverwalk binary at $COVERWALK: install it" \
    "(cmake --install build), submit from the checkout that holds" \
    "build/experiments/coverwalk, or set COVERWALK" >&2
  exit 2
fi

shard="${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}"
echo "sweep_array.sbatch: shard $shard of $SWEEP into $DIR with $COVERWALK" >&2
"$COVERWALK" sweep "$SWEEP" --out "$DIR" --shard "$shard" --jobs "${JOBS:-1}"
