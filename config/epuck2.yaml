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
    trace_topic: ~/network_trace
    publish_trace: true

    # Sensor bearings (CCW from heading): ps0 -17, ps1 -46, ps2 -90, ps3 -151, ps4 151,
    # ps5 90, ps6 46, ps7 17 deg; network quadrant q spans [45q, 45q+45) deg. ps2 (-90 = 270)
    # sits on the 5/6 boundary and is given quadrant 5 so every quadrant has one sensor.
    ir_quadrants: [7, 6, 5, 4, 3, 2, 1, 0]
    light_quadrants: [7, 6, 5, 4, 3, 2, 1, 0]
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

    cruise_speed: 0.12              # [m/s] below the e-puck2's 0.154 m/s wheel limit
    heading_gain: 4.0
    align_tolerance: 0.35

    max_linear_speed: 0.12
    max_angular_speed: 3.0          # 2 x 0.154 m/s / 0.053 m wheel separation = 5.8 rad/s max
    command_timeout: 0.25
    sensor_timeout: 0.5
