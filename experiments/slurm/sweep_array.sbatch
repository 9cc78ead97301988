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
# sbatch passes the submitting shell's environment to the tasks (its default
# --export=ALL), which is how SWEEP, DIR and the optional variables below
# reach them; on a cluster whose sbatch defaults to --export=NONE, add
# --export=ALL. Relative SWEEP and DIR are taken from the folder sbatch was
# run from (each task starts there), and so is this file's --output.
#
# The binary, found as the README says: $COVERWALK when set, else coverwalk
# on PATH (after `cmake --install build`: /usr/local/bin by default), else
# the build tree's build/experiments/coverwalk in the folder sbatch was run
# from ($SLURM_SUBMIT_DIR: Slurm runs a copy of this script, whose own path
# does not lead back to the checkout). The task's first line names it.
#
# Shard i of N runs the cells with index % N == i, i counted from 0 (see
# `coverwalk sweep SWEEP --list --shard i/N`). i is SLURM_ARRAY_TASK_ID; N is
# SHARDS when set, else the array's task count SLURM_ARRAY_TASK_COUNT, and
# then --array must be 0-<N-1> (a %limit is fine: --array=0-15%4): a task of
# any other array exits 2 before it runs anything. Check the sweep first
# (every cell's config overrides are validated, as every task does before it
# runs anything):
#   coverwalk sweep "$SWEEP" --list
#
# Optional variables: JOBS, the cells a task runs at once (`sweep --jobs`,
# default 1); SHARDS, N, to resubmit some of the N shards (below). Each
# cell's plan runs as many threads as the task has CPUs in its affinity mask
# (with JOBS=J, that / J): what --cpus-per-task gives it where Slurm binds
# tasks to their CPUs (task/affinity or task/cgroup, the usual setup), all
# the node's cores where it does not (task/none); there, set them in the
# sweep file's plan_args: `plan_args: [--no-figures, --threads, "2"]`
# matches --cpus-per-task=2. The results do not depend on the thread count.
#
# A task exits with its shard's sweep status: 0 when all its cells are done,
# 4 when some failed (their error.txt says why; Slurm marks the task FAILED).
# A task stopped by scancel or its time limit (CANCELLED, TIMEOUT) leaves its
# running cells interrupted and the rest missing. When every task has ended,
# write results.csv, summary.md, summary.csv (exit 4 while some cells failed
# or are missing), e.g. as a dependent job that runs however the tasks ended:
#   jid=$(sbatch --parsable --array=0-15 experiments/slurm/sweep_array.sbatch)
#   sbatch --dependency=afterany:$jid --output=coverwalk-merge-%j.out \
#     --wrap "${COVERWALK:-coverwalk} sweep $SWEEP --out $DIR --merge"
#
# Resubmitting: the same sbatch command again reruns every shard's unfinished
# cells (the done ones are skipped). To rerun only some shards, name them and
# give N: shard k % N holds the cell with index k (results.csv's id, the
# index counted from 000), e.g. shards 3 and 7 of 16:
#   SHARDS=16 sbatch --array=3,7 experiments/slurm/sweep_array.sbatch
# then merge again.
#
# Without Slurm, the same shards with GNU parallel (N = 8 here, on this
# machine or, with --sshloginfile, on many sharing DIR), then the merge:
#   parallel -j 8 coverwalk sweep "$SWEEP" --out "$DIR" --shard {}/8 --quiet \
#     ::: $(seq 0 7) && coverwalk sweep "$SWEEP" --out "$DIR" --merge
# (shards run into separate folders instead: --out MERGED --merge DIR0 DIR1 ...)
#
# tests/slurm/slurm_sweep_test.sh runs this file under a private single-node
# Slurm (the README's "Sweeps" section).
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

if [[ -n "${SHARDS:-}" ]]; then
  shards=$SHARDS
else
  shards=${SLURM_ARRAY_TASK_COUNT:?submit as a job array: sbatch --array=0-<N-1> (N shards)}
  if [[ "${SLURM_ARRAY_TASK_MIN:-}" != 0 ||
        "${SLURM_ARRAY_TASK_MAX:-}" != "$((shards - 1))" ]]; then
    echo "sweep_array.sbatch: this array's ${shards} tasks run from" \
      "${SLURM_ARRAY_TASK_MIN:-?} to ${SLURM_ARRAY_TASK_MAX:-?}, not 0 to" \
      "$((shards - 1)): submit --array=0-<N-1> for N shards, or set SHARDS=N" \
      "to run some of N shards (SHARDS=16 sbatch --array=3,7 ...)" >&2
    exit 2
  fi
fi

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

shard="${SLURM_ARRAY_TASK_ID}/${shards}"
echo "sweep_array.sbatch: shard $shard of $SWEEP into $DIR with $COVERWALK" >&2
"$COVERWALK" sweep "$SWEEP" --out "$DIR" --shard "$shard" --jobs "${JOBS:-1}"
