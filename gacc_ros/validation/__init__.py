"""The one validation layer: every boundary where outside data enters gacc_ros checks it here.

One module per boundary (docs/limits.md lists what each checks and the limits):
- args: command-line values (exact types, finite, within the documented maxima);
- files: input files (regular, bounded size, UTF-8 text) and output paths, checked before work;
- yamlfile: YAML documents (no duplicate keys, a mapping at the root);
- checkpoint: checkpoint.npz contents before a resume or a test phase;
- tables: CSV tables that `gacc report` reads;
- sensors: RobotSensors messages a controller receives.
Each refusal raises a GaccError subclass whose message is one line naming the input.
"""
