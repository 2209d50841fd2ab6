# The paper's scale (4.4, 4.5, Table 1): team 50, lifetimes of 10 epochs x 1000 iterations,
# 100 generations, the six methods in all ten environments, 20 runs per cell, 100 test
# lifetimes, the lesion of every CONE team (6.2). Only the team 100 half of the paper's grid is
# left out (add 100 to `teams` for it).
#
#   gacc experiment --config config/experiment_paper_scale.yaml --out runs/paper_scale --num-cpus 2
#   gacc report runs/paper_scale --out runs/paper_scale/report
#
# Time per run: not measured yet. An estimate from the 10-epoch grid (config/experiment_ten_epochs.yaml,
# team 20: 11-13 minutes a run on both cores): with the lifetimes budget a generation runs
# the same robot-lifetimes at team 50 as at team 20 (Table 1's 10000 genotypes / team
# populations), so a run should take a similar time, more where 50 robots crowd each other's
# sensors. 1200 runs of about 12 minutes: about 240 hours on two cores; a machine with more
# cores (--num-cpus, or a Ray cluster with --address) divides that.
name: paper_scale
methods: [cone, mesp, ccga, cone-1, cone-2, cone-3]
envs: ["1", "2", "3", "4", "5", "6", "7", "8", "9", "10"]
teams: [50]
runs: 20
seed: 2027
seeding: paired
test_lifetimes: 100
lesion_methods: [cone]
cpus_per_run: 1
shaping: null
shaped: docs/results/paper_length/shaped.json
params:
  generations: 100
  epochs: 10
  iterations: 1000
  budget: lifetimes
  individual_credit: individual
