rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 967503942
  starting_time:
    nanoseconds_since_epoch: 1798047498994280027
  message_count: 14
  topics_with_message_count:
  - topic_metadata:
      name: /excitation_state
      type: tribo_interfaces/msg/ExcitationState
      serialization_format: cdr
      offered_qos_profiles:
      - history: unknown
        depth: 0
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_9f2531edb75951b93d789e2b7dce87e3a0dd2773ed7124b977dbec89182544b6
    message_count: 3
  - topic_metadata:
      name: /clock
      type: rosgraph_msgs/msg/Clock
      serialization_format: cdr
      offered_qos_profiles:
      - history: unknown
        depth: 0
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564
    message_count: 2
  - topic_metadata:
      name: /bearing_kinematics
      type: tribo_interfaces/msg/BearingKinematics
      serialization_format: cdr
      offered_qos_profiles:
      - history: unknown
        depth: 0
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_19303597bf4a2b7d68a9dd480588626f43307edc3135cfcc3095a88962200ebd
    message_count: 3
  - topic_metadata:
      name: /compute_bearing_forces/_service_event
      type: tribo_interfaces/srv/ComputeBearingForces_Event
      serialization_format: cdr
      offered_qos_profiles:
      - history: unknown
        depth: 0
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_cfc1e7629384d63b2b13ef841144e720df25355982d58d6675ad019e62de265c
    message_count: 6
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - nested_rollers_0.mcap
  files:
  - path: nested_rollers_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1798047498994280027
    duration:
      nanoseconds: 967503942
    message_count: 14
  custom_data:
    tribosim.config_attachment: config.yaml
    tribosim.namespace: /tribosim_ba8003e4
    tribosim.exchange_every: '10'
    tribosim.outcome.status: completed
    tribosim.outcome: completed 20 of 20 steps
  ros_distro: jazzy
