# Snapshot of the whole world at one simulation step.
std_msgs/Header header     # stamp: simulated time of the snapshot (step x step duration); frame_id: "world", the frame of every pose below
uint32 step                # simulation iteration (0 = first)
string env                 # environment name (e.g. "env1"; gacc_ros.task registry)
uint64 seed                # lifetime seed the epoch was started from
uint32 epoch               # epoch index within the lifetime
RobotState[] robots        # one per robot, ordered by robot_id
BlockState[] blocks        # one per block, ordered by block_id
Structure[] structures     # structures started so far
float64 fitness            # fitness so far this epoch: blocks placed in correct sequence
# For the world node's clients; all per-epoch, reset by ResetEpoch.
uint32 iterations          # iterations of this epoch (the epoch is done at step == iterations)
bool done                  # true once step == iterations (no further steps this epoch)
uint32[] behaviour         # behaviour counts this epoch, shape [n, 8], row-major
uint32[] switches          # action switches this epoch, length n
uint32[] robot_placed      # blocks each robot placed this epoch, length n (individual credit, E-16)
uint32[] robot_counts      # per-robot counts this epoch, shape [n, 6], row-major: placed, drops, zone drops, zone grips, refused placements, blocks handed on (gacc_ros.core.layout.ROBOT_COUNTS order)
uint32[] faults            # steps this epoch without a valid motor command, per robot, length n
float64[15] stats          # per-epoch statistics, layout.NSTAT of them (fixed size: an empty float64 sequence is aligned differently by some CDR readers), gacc_ros.world.layout.STAT_NAMES order
