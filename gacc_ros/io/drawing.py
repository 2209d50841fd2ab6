"""How the world is drawn: the one statement of its look, which its three drawings share:
io/markers.py (a visualization_msgs/MarkerArray for RViz), recording/batch_encode.py (the
same markers, in batches) and view/scene.py (a Foxglove SceneUpdate). Frame `world`, metres,
REP 103; heights are above the floor (z = 0).
"""

from __future__ import annotations

FRAME = "world"
COLOR_A = (1.0, 0.55, 0.0, 1.0)  # type A blocks: dim orange
COLOR_B = (1.0, 0.95, 0.2, 1.0)  # type B blocks: bright yellow
COLOR_ROBOT = (0.2, 0.45, 0.9, 0.9)
COLOR_FAULT = (0.9, 0.1, 0.1, 0.9)  # a robot whose last step had no valid command
COLOR_ARENA = (0.8, 0.8, 0.8, 1.0)
COLOR_ZONE = (0.3, 0.8, 0.3, 0.35)
COLOR_HEADING = (0.0, 0.0, 0.0, 1.0)

ARENA_LINE = 0.02  # the wall outline's width
ZONE_Z, ZONE_THICKNESS = -0.001, 0.001  # a thin slab just below the floor
ROBOT_Z, ROBOT_HEIGHT = 0.005, 0.01  # a disc of the robot's radius
HEADING_Z, HEADING_LINE = 0.012, 0.005
HEADING_LENGTH = 1.5  # robot radii
CARRIED_Z = 0.03  # a carried block, above its robot
SHOWN_BLOCK = 4.0  # free and carried blocks drawn this many times their side: 1 cm is not seen in a 10 m arena


def block_z(block_size: float) -> float:
    """The height free and placed blocks are drawn at."""
    return block_size * 2
