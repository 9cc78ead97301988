# An example `coverwalk sweep` file: 3 x 2 x 5 = 30 cells, ids 000..029, the
# last key varying fastest (000: planner.k=5 solver.lp=clp seed=1, 001: ...
# seed=2, ...). Print them with
#   coverwalk sweep experiments/slurm/example_sweep.yaml --list
config: ../../configs/cubes.yaml   # relative to this file
parameters:
  planner.k: [5, 10, 20]           # any config key path, as for --set
  solver.lp: [clp, ipopt]
  seed: [1, 2, 3, 4, 5]            # goes to plan's --seed
plan_args: [--no-figures]          # appended to every plan command
