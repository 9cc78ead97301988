#!/bin/bash
# A `coverwalk sweep` as a Slurm job array: one array task per shard, all
# writing into one sweep folder on a shared file system. Cells are
# independent and a cell is done iff DIR/cells/<id>/summary.json exists, so
# a task that is pre-empted or times out can simply be resubmitted: it reruns
# only its unfinished cells.
#
#   SWEEP=experiments/sweeps/my_sweep.yaml DIR=/scratch/$USER/my_sweep \
#     sbatch --array=0-15 experiments/slurm/sweep_array.sbatch
#
# Shard i of N runs the cells with index % N == i (see `coverwalk sweep
# SWEEP --list --shard i/N`). --array must start at 0 and be contiguous:
# SLURM_ARRAY_TASK_COUNT is then N. Check the sweep first (every cell's
# config overrides are validated before anything runs, in every task):
#   coverwalk sweep "$SWEEP" --list
#
# When every task has finished, write results.csv, summary.md, summary.csv:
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
#
#SBATCH --job-name=coverwalk-sweep
#SBATCH --output=coverwalk-sweep-%A_%a.out
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=04:00:00

set -euo pipefail

: "${SWEEP:?set SWEEP to the sweep file}"
: "${DIR:?set DIR to the sweep folder (shared by every task)}"
COVERWALK=${COVERWALK:-coverwalk}

"$COVERWALK" sweep "$SWEEP" --out "$DIR" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --jobs "${JOBS:-1}"
