# One building block (paper 3.2).
uint8 TYPE_A=1             # low-intensity light on top; gripped at half width
uint8 TYPE_B=2             # high-intensity light on top; gripped at full width

uint32 block_id            # block index, 0..Q-1
uint8 type                 # TYPE_*
Pose2D pose                # world-frame pose of the block centre (metres, radians)
int32 carried_by           # robot_id of the robot carrying it, -1 when none
bool placed                # true once placed in the construction zone
int32 structure_id         # Structure.structure_id it belongs to, -1 when not part of one
