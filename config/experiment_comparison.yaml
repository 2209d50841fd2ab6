# The 15-generation comparison grid, sized for about 1.5-2 hours on this project's 2-core machine.
#   gacc experiment --config config/experiment_comparison.yaml --out runs/comparison --num-cpus 2
#   gacc report runs/comparison/results.csv --out docs/results/comparison
# Resumable: run the same command again after an interruption. Scale against the paper
# (4.4, 4.5, Table 1) and against the specialization evidence runs (docs/results/README.md):
#   CONE, MESP, CCGA: envs 1, 4, 9 (where the sequence rule binds hardest), 10 at team 20 and
#   env 4 at team 50, 8 runs each; CONE-1/2/3: envs 4 and 9 at team 20, 4 runs each.
#   Table 1's population (10000 / team: 500 at team 20, 200 at team 50) for CONE, MESP and the
#   ablations; the lifetimes budget (E-12a), so CCGA spends CONE's lifetimes (P / 4 genotypes).
#   15 generations (paper 100; evidence runs 50) of 2 x 1000-iteration lifetimes (paper and
#   evidence runs: 10 x 1000 / 2 x 1000); 100 test lifetimes (4.5); lesion of every CONE team.
name: comparison
methods: [cone, mesp, ccga]
envs: ["1", "4", "9", "10"]
teams: [20]
runs: 8
seed: 2026
seeding: per_method   # its committed results were made before paired seeds; keep their seeds
test_lifetimes: 100
lesion_methods: [cone]
cpus_per_run: 1
shaping: {generations: 20, population: 200, seed: 1}
cells:
  - {}
  - {envs: ["4"], teams: [50]}
  - {methods: [cone-1, cone-2, cone-3], envs: ["4", "9"], runs: 4}
params:
  generations: 15
  epochs: 2
  iterations: 1000
  budget: lifetimes
