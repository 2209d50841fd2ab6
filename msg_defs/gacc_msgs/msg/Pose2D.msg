# A planar pose in the world frame (REP 103: x east, y north, theta counter-clockwise from +x).
float64 x      # position, metres
float64 y      # position, metres
float64 theta  # heading, radians, in (-pi, pi]
