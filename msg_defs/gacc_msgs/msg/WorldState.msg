# Snapshot of the whole world at one simulation step.
builtin_interfaces/Time stamp  # simulated time of the snapshot (step x step duration)
uint32 step                # simulation iteration (0 = first)
string env                 # environment name (e.g. "env1"; gacc_ros.task registry)
uint64 seed                # lifetime seed the epoch was started from
uint32 epoch               # epoch index within the lifetime
RobotState[] robots        # one per robot, ordered by robot_id
BlockState[] blocks        # one per block, ordered by block_id
Structure[] structures     # structures started so far
float64 fitness            # fitness so far this epoch: blocks placed in correct sequence
