# A tiny grid for the tests and a smoke run (seconds on 2 CPUs). Not a reproduction.
#   gacc experiment --config config/experiment_tiny.yaml --out runs/tiny
name: tiny
methods: [cone, mesp]
envs: ["1"]
teams: [4]
runs: 2
seed: 0
seeding: paired
test_lifetimes: 4
lesion_methods: [cone]
cpus_per_run: 1
shaping: null
params:
  generations: 2
  epochs: 1
  iterations: 40
  genotypes_per_population: 8
