# robot_controller profile for the e-puck2 (real robot with its ROS 2 driver, or Webots'
# webots_ros2_epuck). Use:
#   ros2 run gacc_ros robot_controller --ros-args --params-file epuck2.yaml -p weights_file:=robot_0.json
# Every key, its range and its meaning: gacc_ros/deploy/config.py; docs/deploy.md says which to
# change for another robot. Values below that are not e-puck2 facts are marked "calibrate".
/**/robot_controller:   # any namespace: one robot_controller per robot namespace
  ros__parameters:
    weights_file: ""            # set with -p weights_file:=... (output of 'gacc export')
    robot: 0                    # robot index when weights_file is a whole team
    control_rate_hz: 10.0       # one network iteration per 0.1 s, as iteration_dt (Table 1)

    ir_topics: [ps0, ps1, ps2, ps3, ps4, ps5, ps6, ps7]
    light_topics: [ls0, ls1, ls2, ls3, ls4, ls5, ls6, ls7]
    odom_topic: odom
    cmd_vel_topic: cmd_vel
    gripper_topic: gripper          # the e-puck2 has no gripper: an add-on listens here
    light_setting_topic: light_setting
    carrying_topic: carrying        # the gripper add-on's "holding a block" state
    carrying_type: bool             # std_msgs/Bool; 'uint8' for std_msgs/UInt8 (non-zero = holding)
    trace_topic: ~/network_trace
    publish_trace: true

    # Sensor bearings [rad, REP 103: CCW from the robot's heading], ps_i and ls_i share a housing:
    # ps0 -17, ps1 -46, ps2 -90, ps3 -151, ps4 151, ps5 90, ps6 46, ps7 17 deg (beam directions
    # of Webots' E-puck.proto). A sensor feeds quadrant floor((bearing mod 360 deg) / 45 deg)
    # (sensor_world_frame 0, as the controllers are evolved), or, with sensor_world_frame 1,
    # floor(((bearing + heading) mod 360 deg) / 45 deg) with the odometry heading.
    ir_bearings: [-0.30, -0.80, -1.5707963, -2.64, 2.64, 1.5707963, 0.80, 0.30]
    light_bearings: [-0.30, -0.80, -1.5707963, -2.64, 2.64, 1.5707963, 0.80, 0.30]
    sensor_world_frame: 0           # keep as the controller was evolved (gacc_ros.params)
    move_world_frame: 0             # dx, dy in the robot's frame, as evolved (gacc_ros.params)
    ir_range_from_message: true     # the driver fills Range.min_range / max_range
    ir_min_range: 0.005             # used only if the messages carry no limits [m]
    ir_max_range: 0.07
    light_lux_ambient: 0.0          # calibrate: reading with no block lamp in view
    light_lux_full: 1000.0          # calibrate: reading with a type B lamp touching the robot
    light_a_max: 0.5                # calibrate: brightest scaled reading of a type A lamp
    light_b_min: 0.5                # calibrate: dimmest scaled reading that counts as type B

    d_max: 0.1                      # as evolved: move_range_frac 0.01 x 10 m arena (Table 1)
    light_threshold: 0.55
    gripper_threshold: 0.75
    carry_homing: 1                 # as evolved: while carrying, the move frame's +x points at the zone
    zone_x: 0.5                     # calibrate: construction-zone centre in the odom frame [m]
    zone_y: 0.5                     #   (0.5, 0.5: the centre of standin_robot's default 1 m arena)

    cruise_speed: 0.12              # [m/s] below the e-puck2's 0.154 m/s wheel limit
    heading_gain: 4.0
    align_tolerance: 0.35

    max_linear_speed: 0.12
    max_angular_speed: 3.0          # 2 x 0.154 m/s / 0.053 m wheel separation = 5.8 rad/s max
    command_timeout: 0.25
    sensor_timeout: 0.5
