# The largest grid that fits one 2-core machine in a few minutes (202 s on this project's machine; docs/experiments.md).
#   gacc experiment --config config/experiment_local.yaml --out runs/local --num-cpus 2
#   gacc report runs/local/results.csv --out docs/results --bench benchmarks/out/experiment.json
# Scale against the paper (sections 4.4, 4.5, Table 1):
#   6 methods (cone, mesp, ccga, cone-1/2/3) x envs 1, 4, 10 x team 20 x 2 runs = 36 runs
#   (paper: 3 methods + 3 ablations x 10 envs x teams 50/100 x 20 runs = 2400 runs);
#   25 generations (paper 100), 60 genotypes per population (paper 10000 / team: 200 / 100),
#   lifetimes of 2 epochs x 1000 iterations (paper 10 x 1000), 100 test lifetimes (as the paper);
#   shaping once per grid: 7 tasks x 20 generations x 200 genotypes on 2 x 1000-iteration lifetimes.
name: local
methods: [cone, mesp, ccga, cone-1, cone-2, cone-3]
envs: ["1", "4", "10"]
teams: [20]
runs: 2
seed: 2011
seeding: per_method   # its committed results were made before paired seeds; keep their seeds
test_lifetimes: 100
lesion_methods: [cone]
cpus_per_run: 1
shaping: {generations: 20, population: 200, seed: 1}
params:
  generations: 25
  genotypes_per_population: 60
  epochs: 2
  iterations: 1000
