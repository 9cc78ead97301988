# A sweep of two cells over configs/cubes.yaml for the JSON reference test
# (README.md beside this file): `--merge` writes its sweep.json without
# running the cells.
config: ../../../configs/cubes.yaml
parameters:
  planner.k: [5, 10]
  seed: [1]
plan_args: [--no-figures, --quiet]
