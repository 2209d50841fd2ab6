# The paper-length grid's follow-up: the paper's lifetime of 10 epochs (4.4: "each lifetime
# lasts 10 epochs"), not 2, for CONE and CCGA on environment 9 (the rule binds hard).
#
# Why: the 2-epoch runs of config/experiment_paper_length.yaml select on luck. Their fittest
# teams' training fitness is 48-54 blocks per epoch, their test mean 35-38, and they are limited
# by how well they forage, not by a jammed zone (docs/results/paper_length/README.md). Averaging
# a genotype's fitness over 10 epochs should select on forage quality instead.
#
# Paired with the 2-epoch grid: the same grid seed and `seeding: paired`, so run r here starts
# from the same seed and meets the same test layouts as run r of CONE and CCGA on environment 9
# there. Cost measured here: about 22 CPU-minutes a run (11-13 minutes on both cores), 3 CPU-hours
# for the 8 runs.
#
#   gacc experiment --config config/experiment_ten_epochs.yaml --out runs/ten_epochs --num-cpus 2
#   scripts/commit_grid_results.sh docs/results/ten_epochs
#   gacc report docs/results/ten_epochs --out docs/results/ten_epochs/report
name: ten_epochs
methods: [cone, ccga]
envs: ["9"]
teams: [20]
runs: 4
seed: 2027
seeding: paired
test_lifetimes: 100
lesion_methods: [cone]
cpus_per_run: 2   # one run at a time on both cores: runs finish one by one, so a session's end loses less
shaping: null
shaped: docs/results/paper_length/shaped.json
results: docs/results/ten_epochs
params:
  generations: 100
  epochs: 10
  iterations: 1000
  budget: lifetimes
  individual_credit: individual
