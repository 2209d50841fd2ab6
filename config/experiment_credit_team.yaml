# The credit measurement behind E-16 (docs/evolution.md), team credit: CONE and CCGA, env 4,
# team 20, with the comparison grid's scale (config/experiment_comparison.yaml).
#   gacc experiment --config config/experiment_credit_team.yaml --out runs/credit_team --num-cpus 2
name: credit_team
methods: [cone, ccga]
envs: ["4"]
teams: [20]
runs: 3
seed: 2026
seeding: per_method   # its committed results were made before paired seeds; keep their seeds
test_lifetimes: 100
lesion_methods: []
cpus_per_run: 1
shaping: {generations: 20, population: 200, seed: 1}
params:
  generations: 15
  epochs: 2
  iterations: 1000
  budget: lifetimes
  individual_credit: team
