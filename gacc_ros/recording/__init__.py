"""Recording an embedded run to an MCAP bag and verifying a bag by re-simulation.

Above the evaluators (it re-runs lifetimes) and the ROS interface (gacc_ros.interface, so a
recorded bag has the live graph's topics and messages).
"""
