# The first evidence run: CONE, MESP and CCGA on environment 4 with 20 robots and Table 1's
# population (500 genotypes per population), from the shaped controller, 3 seeds each.
#   gacc experiment --config config/experiment_env4.yaml --out runs/env4 --num-cpus 2
#   gacc report runs/env4/results.csv --out docs/results/env4
name: env4
methods: [cone, mesp, ccga]
envs: ["4"]
teams: [20]
runs: 3
seed: 2011
seeding: per_method   # its committed results were made before paired seeds; keep their seeds
test_lifetimes: 20
lesion_methods: []
cpus_per_run: 1
shaping: {generations: 20, population: 200, seed: 1}
params:
  generations: 50
  epochs: 2
  iterations: 1000
