# The paper's scale (4.4, 4.5, Table 1): team 50, lifetimes of 10 epochs x 1000 iterations,
# 100 generations, the six methods in all ten environments, 20 runs per cell, 100 test
# lifetimes, the lesion of every CONE team (6.2). Only the team 100 half of the paper's grid is
# left out (add 100 to `teams` for it).
#
#   gacc experiment --config config/experiment_paper_scale.yaml --out runs/paper_scale --num-cpus 2
#   gacc report runs/paper_scale --out runs/paper_scale/report
#
# Time per run, measured on the team-50 grid (config/experiment_team50.yaml, environment 9,
# docs/results/team50/runs/*/done.json): 660-847 s of evolution a run on both cores of this
# 2-core machine under a load of about 8 from other work; about 4.5 minutes on an idle one
# (`python benchmarks/run.py generation` measures one generation). 1200 runs of 5-14 minutes:
# about 100-280 hours on two cores; a machine with more cores (--num-cpus, or a Ray cluster
# with --address) divides that.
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
