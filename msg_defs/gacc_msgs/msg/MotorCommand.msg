# One robot's controller output for one simulation step (paper 3.3.5).
# The executed action is the motor output with the highest value.

# action: index of the executed motor output (gacc_ros.world.actions.Action).
uint8 ACTION_MOVE_X=0      # MO-0, left/x wheel motor (a move, with MO-1)
uint8 ACTION_MOVE_Y=1      # MO-1, right/y wheel motor (a move, with MO-0)
uint8 ACTION_GRIPPER=2     # MO-2, gripper motor
uint8 ACTION_LIGHT=3       # MO-3, light detection sensor setting

std_msgs/Header header     # the header of the RobotSensors it answers (same stamp and frame: the move is in the robot's frame)
uint32 step                # simulation iteration the command is for (the sensors' step)
uint32 robot_id            # robot index in the team, 0..n-1
uint8 action               # ACTION_*: argmax(outputs)
float64[] outputs          # motor outputs MO-0..MO-3 (exactly 4), sigmoid activations in [0, 1]; unbounded so that a wrong size reaches the world and is refused
