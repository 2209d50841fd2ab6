# The comparison at the paper's team size (4.4, Table 6): CONE, CCGA and MESP with teams of 50
# and the paper's lifetimes of 10 x 1000 iterations, environment 9, 6 runs per method paired by
# seed, from the same shaped start as the team-20 grids, so that team size is what changes.
#
# Readings: the open drop (I-9b) and provenance credit (E-17), the two readings under which
# dropping can pay at all (docs/results/roles_screening/: at team 20 they change nothing; the
# open-drop probes pay 1.5-4.6 blocks per epoch at team 50, docs/results/paper_length/
# jam_open_drop.md). Cost: about 4.5 minutes a run on both cores of an idle 2-core machine
# (3 x 10^9 robot-steps; docs/results/team50/README.md has the measured times).
#
#   gacc experiment --config config/experiment_team50.yaml --num-cpus 2
#   scripts/commit_grid_results.sh docs/results/team50
#   gacc report docs/results/team50 --out docs/results/team50/report
name: team50
methods: [cone, ccga, mesp]
envs: ["9"]
teams: [50]
runs: 6
seed: 2027
seeding: paired
test_lifetimes: 100
lesion_methods: [cone]
cpus_per_run: 2
shaping: null
shaped: docs/results/paper_length/shaped.json
results: docs/results/team50
out: runs/team50
params:
  generations: 100
  epochs: 10
  iterations: 1000
  budget: lifetimes
  credit: provenance
  drop_reading: 1
