# The roles screening factorial (credit x drop reading), cell: credit individual, drop_reading 1.
# CONE, environment 9, team 20, 2 x 1000 iterations, 100 generations, 3 runs paired by seed
# with runs 0-2 of CONE on environment 9 of config/experiment_paper_length.yaml (same grid seed),
# from the same shaped start. The cell individual / drop_reading 0 is that grid's reading.
# Measured here: about 6 CPU-minutes a run. All six cells: scripts/screen_roles.sh.
#
#   gacc experiment --config config/screening/roles_individual_drop1.yaml --num-cpus 2
name: roles_individual_drop1
methods: [cone]
envs: ["9"]
teams: [20]
runs: 3
seed: 2027
seeding: paired
test_lifetimes: 100
lesion_methods: [cone]
cpus_per_run: 2
shaping: null
shaped: docs/results/paper_length/shaped.json
results: docs/results/roles_screening/individual_drop1
out: runs/roles_screening/individual_drop1
params:
  generations: 100
  epochs: 2
  iterations: 1000
  budget: lifetimes
  credit: individual
  drop_reading: 1
