# The sweep tests/slurm/slurm_sweep_test.sh runs as a Slurm job array of 4
# shards (cells 000 004 | 001 005 | 002 | 003) and as one local sweep, and
# compares: 2 x 3 = 6 cells of the cubes config, each a fraction of a second.
config: ../../configs/cubes.yaml   # relative to this file
parameters:
  planner.k: [5, 10]
  seed: [1, 2, 3]
plan_args: [--no-figures]
