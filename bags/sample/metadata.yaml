rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 81300000000
  starting_time:
    nanoseconds_since_epoch: 0
  message_count: 19343
  topics_with_message_count:
  - topic_metadata:
      name: /gacc/run
      type: std_msgs/msg/String
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18
    message_count: 1
  - topic_metadata:
      name: /evolution/generation_summary
      type: gacc_msgs/msg/GenerationSummary
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_53b5696aa6f6e80bd2d4d0911287d8a6836efb6bacd8b9b5f2eb63c71036b37a
    message_count: 12
  - topic_metadata:
      name: /evolution/team
      type: gacc_msgs/msg/ControllerWeights
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_dec6e17aced048599dac1c4eb58dff65195967b1371ecdc473d8bd01a862efcc
    message_count: 120
  - topic_metadata:
      name: /robot_0/sensors
      type: gacc_msgs/msg/RobotSensors
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_bed7d4c82ae09a579f5a50ba45e3eb4ccb0bf0ff2928a0b06f39c76bb833fcfc
    message_count: 800
  - topic_metadata:
      name: /robot_0/motor_cmd
      type: gacc_msgs/msg/MotorCommand
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_83f5e8fd8c888e9e60adc7109b0cb76e0bebfdd5bf620dd3b43ae2b897ee19ef
    message_count: 800
  - topic_metadata:
      name: /robot_1/sensors
      type: gacc_msgs/msg/RobotSensors
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_bed7d4c82ae09a579f5a50ba45e3eb4ccb0bf0ff2928a0b06f39c76bb833fcfc
    message_count: 800
  - topic_metadata:
      name: /robot_1/motor_cmd
      type: gacc_msgs/msg/MotorCommand
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_83f5e8fd8c888e9e60adc7109b0cb76e0bebfdd5bf620dd3b43ae2b897ee19ef
    message_count: 800
  - topic_metadata:
      name: /robot_2/sensors
      type: gacc_msgs/msg/RobotSensors
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_bed7d4c82ae09a579f5a50ba45e3eb4ccb0bf0ff2928a0b06f39c76bb833fcfc
    message_count: 800
  - topic_metadata:
      name: /robot_2/motor_cmd
      type: gacc_msgs/msg/MotorCommand
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_83f5e8fd8c888e9e60adc7109b0cb76e0bebfdd5bf620dd3b43ae2b897ee19ef
    message_count: 800
  - topic_metadata:
      name: /robot_3/sensors
      type: gacc_msgs/msg/RobotSensors
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_bed7d4c82ae09a579f5a50ba45e3eb4ccb0bf0ff2928a0b06f39c76bb833fcfc
    message_count: 800
  - topic_metadata:
      name: /robot_3/motor_cmd
      type: gacc_msgs/msg/MotorCommand
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_83f5e8fd8c888e9e60adc7109b0cb76e0bebfdd5bf620dd3b43ae2b897ee19ef
    message_count: 800
  - topic_metadata:
      name: /robot_4/sensors
      type: gacc_msgs/msg/RobotSensors
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_bed7d4c82ae09a579f5a50ba45e3eb4ccb0bf0ff2928a0b06f39c76bb833fcfc
    message_count: 800
  - topic_metadata:
      name: /robot_4/motor_cmd
      type: gacc_msgs/msg/MotorCommand
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_83f5e8fd8c888e9e60adc7109b0cb76e0bebfdd5bf620dd3b43ae2b897ee19ef
    message_count: 800
  - topic_metadata:
      name: /robot_5/sensors
      type: gacc_msgs/msg/RobotSensors
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_bed7d4c82ae09a579f5a50ba45e3eb4ccb0bf0ff2928a0b06f39c76bb833fcfc
    message_count: 800
  - topic_metadata:
      name: /robot_5/motor_cmd
      type: gacc_msgs/msg/MotorCommand
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_83f5e8fd8c888e9e60adc7109b0cb76e0bebfdd5bf620dd3b43ae2b897ee19ef
    message_count: 800
  - topic_metadata:
      name: /robot_6/sensors
      type: gacc_msgs/msg/RobotSensors
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_bed7d4c82ae09a579f5a50ba45e3eb4ccb0bf0ff2928a0b06f39c76bb833fcfc
    message_count: 800
  - topic_metadata:
      name: /robot_6/motor_cmd
      type: gacc_msgs/msg/MotorCommand
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_83f5e8fd8c888e9e60adc7109b0cb76e0bebfdd5bf620dd3b43ae2b897ee19ef
    message_count: 800
  - topic_metadata:
      name: /robot_7/sensors
      type: gacc_msgs/msg/RobotSensors
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_bed7d4c82ae09a579f5a50ba45e3eb4ccb0bf0ff2928a0b06f39c76bb833fcfc
    message_count: 800
  - topic_metadata:
      name: /robot_7/motor_cmd
      type: gacc_msgs/msg/MotorCommand
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_83f5e8fd8c888e9e60adc7109b0cb76e0bebfdd5bf620dd3b43ae2b897ee19ef
    message_count: 800
  - topic_metadata:
      name: /robot_8/sensors
      type: gacc_msgs/msg/RobotSensors
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_bed7d4c82ae09a579f5a50ba45e3eb4ccb0bf0ff2928a0b06f39c76bb833fcfc
    message_count: 800
  - topic_metadata:
      name: /robot_8/motor_cmd
      type: gacc_msgs/msg/MotorCommand
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_83f5e8fd8c888e9e60adc7109b0cb76e0bebfdd5bf620dd3b43ae2b897ee19ef
    message_count: 800
  - topic_metadata:
      name: /robot_9/sensors
      type: gacc_msgs/msg/RobotSensors
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_bed7d4c82ae09a579f5a50ba45e3eb4ccb0bf0ff2928a0b06f39c76bb833fcfc
    message_count: 800
  - topic_metadata:
      name: /robot_9/motor_cmd
      type: gacc_msgs/msg/MotorCommand
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_83f5e8fd8c888e9e60adc7109b0cb76e0bebfdd5bf620dd3b43ae2b897ee19ef
    message_count: 800
  - topic_metadata:
      name: /world/state
      type: gacc_msgs/msg/WorldState
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_32c855f8357235c2ca354266e2880dc1080147f1af3526d9f41f5f6613649859
    message_count: 802
  - topic_metadata:
      name: /clock
      type: rosgraph_msgs/msg/Clock
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564
    message_count: 802
  - topic_metadata:
      name: /world/markers
      type: visualization_msgs/msg/MarkerArray
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_86cb8800b6fb05b5eff1abd7a56f62a5641d3ae9a1c29e78e67e704f1d067dcf
    message_count: 802
  - topic_metadata:
      name: /evolution/lifetime
      type: gacc_msgs/msg/LifetimeResult
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_9b9acae6dce2fbcf8dffacf1c102b0536b5c4dd6978046945c0d2967ef0c1ee6
    message_count: 2
  - topic_metadata:
      name: /tf
      type: tf2_msgs/msg/TFMessage
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087
    message_count: 802
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - sample_0.mcap
  files:
  - path: sample_0.mcap
    starting_time:
      nanoseconds_since_epoch: 0
    duration:
      nanoseconds: 81300000000
    message_count: 19343
  custom_data:
    writer: gacc_ros
  ros_distro: kilted
