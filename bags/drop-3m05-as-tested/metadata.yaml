rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data: null
  duration:
    nanoseconds: 197279301
  files:
  - duration:
      nanoseconds: 197279301
    message_count: 1231
    path: drop-3m05-as-tested.mcap
    starting_time:
      nanoseconds_since_epoch: 1797296910160561692
  message_count: 1231
  relative_file_paths:
  - drop-3m05-as-tested.mcap
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1797296910160561692
  storage_identifier: mcap
  topics_with_message_count:
  - message_count: 4
    topic_metadata:
      name: /rig/events
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/TestEvent
      type_description_hash: 
        RIHS01_6bf960ba0328136d427904954442ae5d5ffe0708c3234c25a5e9200fc34aca5f
  - message_count: 36
    topic_metadata:
      name: /rig/raw/carriage_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/floor_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/seat_pan_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/pelvis_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/chest_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/head_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/lumbar_fz
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/seat_ea_fz
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/seat_stroke
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/subfloor_fz_fl
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/subfloor_fz_fr
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/subfloor_fz_rl
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/subfloor_fz_rr
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/subfloor_stroke_front
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/subfloor_stroke_rear
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/shoulder_belt_fz
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/raw/lap_belt_fz
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/carriage_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/floor_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/seat_pan_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/pelvis_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/chest_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/head_az
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/lumbar_fz
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/seat_ea_fz
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/seat_stroke
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/subfloor_fz_fl
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/subfloor_fz_fr
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/subfloor_fz_rl
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/subfloor_fz_rr
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/subfloor_stroke_front
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/subfloor_stroke_rear
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/shoulder_belt_fz
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 36
    topic_metadata:
      name: /rig/filtered/lap_belt_fz
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/SampleBlock
      type_description_hash: 
        RIHS01_4c13385119bdedd091e87b5062c1381ded7e8767fb15677597cddf03a5131f3d
  - message_count: 3
    topic_metadata:
      name: /rig/criteria
      offered_qos_profiles: []
      serialization_format: cdr
      type: rigtwin_interfaces/msg/CriteriaReport
      type_description_hash: 
        RIHS01_0f184e056adb221c141f5559ca9a44719a549e39031cc87163bf7f039bcf27f2
  version: 9
