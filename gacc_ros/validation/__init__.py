"""The low validation layer: the checks of outside data that every layer may use.

- files: input files (regular, bounded size, UTF-8 text) and output paths, checked before work;
- yamlfile: YAML documents (no duplicate keys, a mapping at the root);
- sensors: RobotSensors messages a controller receives.
Checks that need a higher layer live with it: command-line values in cli/_args.py, checkpoints
in evolution/checkpoint.py, grid sizes in experiment/sizes.py, results tables in
analysis/tables.py (docs/limits.md lists them all). Each refusal raises a GaccError subclass
whose message is one line naming the input.
"""
