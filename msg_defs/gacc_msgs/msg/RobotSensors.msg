# What one robot senses at one simulation step (paper 3.3.1, 3.3.2, 3.3.4; figure 4).
# The controller's 16 sensory inputs are ir (SI-0..SI-7) followed by light (SI-8..SI-15).

# light_setting: what the 8 light sensors are tuned to (table 4).
uint8 LIGHT_OFF=0          # not activated yet: light readings are 0
uint8 LIGHT_A=1            # setting 0.1, detects type A (low-intensity) blocks
uint8 LIGHT_B=2            # setting 1.0, detects type B (high-intensity) blocks

# gripper_setting: the width the gripper was last set to (table 4).
uint8 GRIPPER_CLOSED=0     # never activated / closed
uint8 GRIPPER_HALF=1       # half width (0.5): grips type A blocks
uint8 GRIPPER_FULL=2       # maximum width (1.0): grips type B blocks

# carried_type: the type of the block in the gripper.
uint8 CARRY_NONE=0
uint8 CARRY_A=1
uint8 CARRY_B=2

std_msgs/Header header     # stamp: simulated time of the step; frame_id: "robot_<i>/base_link", the frame whose +x the quadrants are counted from
uint32 step                # simulation iteration the readings belong to (0 = first)
uint32 robot_id            # robot index in the team, 0..n-1
float64[8] ir              # IR proximity per sensor quadrant, normalised to [0, 1] (1 = touching)
float64[8] light           # light detection per sensor quadrant, normalised to [0, 1]
uint8 light_setting        # LIGHT_*
uint8 gripper_setting      # GRIPPER_*
uint8 carried_type         # CARRY_*
int32 carried_block        # block_id of the carried block, -1 when none
