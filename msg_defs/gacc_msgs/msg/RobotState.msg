# Ground-truth state of one robot, as the world node sees it.
uint32 robot_id            # robot index in the team, 0..n-1
Pose2D pose                # world-frame pose (metres, radians)
float64 linear_speed       # forward speed along the heading, m/s
float64 angular_speed      # turn rate, rad/s, counter-clockwise positive
uint8 light_setting        # RobotSensors.LIGHT_*
uint8 gripper_setting      # RobotSensors.GRIPPER_*
int32 carried_block        # block_id of the carried block, -1 when none
uint8 last_action          # MotorCommand.ACTION_* executed at the last step
float64[4] outputs         # motor outputs MO-0..MO-3 applied at the last step
bool fault                 # true when the last step had no valid command (the robot did nothing)
