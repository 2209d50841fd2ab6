# The ROS 2 graph (docs/graph.md): one section per process. `gacc graph` and
# launch/gacc_graph.launch.py start one process per section: world* -> world_node,
# controller* -> controller_node, evolution_manager* -> evolution_manager; the section's last
# name is the node name. `/**/` matches the node in any namespace (`-r __ns:=/teamA`).
#
# Order matters. rcl applies the sections that match a node in the order they first appear
# on its command line, and files every `-p` under `/**`; so the node sections come first and
# `/**` (what every node reads: Table 1 parameters of gacc_ros/params.py, env, robots, seed)
# comes last, and a `-p` given after `--params-file` beats this file. No key is in two sections.
/**/world_node:
  ros__parameters:
    mode: lockstep          # lockstep | free
    rate_hz: 10.0           # free mode only
    command_timeout: 0.5    # s; a robot without a command by then does nothing (a fault)
    start_timeout: 10.0
    state_every: 1
    markers_every: 5

/**/controller_0:
  ros__parameters:
    robot_ids: [0, 1, 2]
    weights_file: ""        # empty: the manager loads the genotypes

/**/evolution_manager:
  ros__parameters:
    method: cone
    generations: 2
    run_seed: 0
    evaluator: graph        # graph | embedded
    out_dir: ""
    bag: ""                 # e.g. bags/graph_run (must not exist)

/**:
  ros__parameters:
    env: "1"
    robots: 3
    seed: 0
    epochs: 1
    iterations: 100
    iteration_dt: 0.1
    genotypes_per_population: 2
