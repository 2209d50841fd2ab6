# The comparison at the paper's length (100 generations), in the environments where the
# sequence rule makes specialization pay: 9.1 CPU-hours of evolution on this project's 2 cores
# (measured: the sum of its 84 runs' evolve_seconds), so it ran over several sessions, resuming
# from the repository.
#
#   mkdir -p docs/results/paper_length
#   cp docs/results/roles/shaped_controller.json docs/results/paper_length/shaped.json   # the committed shaped seed
#     (or a new one: gacc shape --out runs/shape && cp runs/shape/shaped_controller.json docs/results/paper_length/shaped.json)
#   gacc experiment --config config/experiment_paper_length.yaml --out runs/paper_length --num-cpus 2
#   nohup scripts/commit_grid_results.sh docs/results/paper_length > /tmp/commit_grid.log 2>&1 &
#   gacc report docs/results/paper_length --out docs/results/paper_length/report
#
# Each finished run's small files (results rows, per-robot rows, fittest team, generation log)
# are written to `results` as it completes; on a fresh clone the same `gacc experiment` command
# skips those runs and continues with the rest. Every run starts from the one shaped controller
# `shaped` (4.4), made once for every grid that names it.
#
# Scale against the paper (4.4, 4.5, Table 1): CONE, MESP, CCGA at team 20 (paper 50, 100) on
# envs 4 (the rule binds lightly: the control), 6, 9 and 10 (it binds hard), 6 runs per cell
# (paper 20); CONE-1/2/3 on env 9, 4 runs each; 100 generations of 2 x 1000-iteration lifetimes
# (paper 10 x 1000); Table 1's population (10000 / team = 500); the lifetimes budget (E-12a);
# individual credit (E-16); 100 test lifetimes; the lesion of every CONE team (6.2).
# Paired: every method of a cell gets the same run seeds and test layouts.
#
# Order: the most informative runs first (the blocks run in this order, run by run inside a
# block): env 9 CONE and CCGA, then env 4, then env 9 MESP and the ablations, then envs 6 and 10.
name: paper_length
methods: [cone, mesp, ccga]
envs: ["4", "6", "9", "10"]
teams: [20]
runs: 6
seed: 2027
seeding: paired
test_lifetimes: 100
lesion_methods: [cone]
cpus_per_run: 1
shaping: null
shaped: docs/results/paper_length/shaped.json
results: docs/results/paper_length
cells:
  - {methods: [cone, ccga], envs: ["9"]}
  - {methods: [cone, mesp, ccga], envs: ["4"]}
  - {methods: [mesp], envs: ["9"]}
  - {methods: [cone-1, cone-2, cone-3], envs: ["9"], runs: 4}
  - {methods: [cone, mesp, ccga], envs: ["6", "10"]}
params:
  generations: 100
  epochs: 2
  iterations: 1000
  budget: lifetimes
  individual_credit: individual
