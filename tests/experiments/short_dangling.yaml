# The dangling experiment shortened for the tests (about a minute of sim time): hang, one pull-up, legs
# raised, knees bent, straight. The recorder keeps every 10th tick, as the 14-minute run's does.
name: short_dangling
robot_model: body
controllers: [jaic]
settle_time: 0.1
target_period: 0.05
motion:
  start: {right_scapula_upward_rotation: 50.0, right_shoulder_abduction: 110.0, right_elbow_pitch: 0.0,
          left_scapula_upward_rotation: 50.0, left_shoulder_abduction: 110.0, left_elbow_pitch: 0.0,
          right_hip_flexion: 0.0, left_hip_flexion: 0.0, right_knee_flexion: 0.0, left_knee_flexion: 0.0}
  move_time: 3.0
  rest_time: 10.0
  waypoints:
    - {label: hang, move_time: 1.0, rest_time: 5.0, posture: {right_elbow_pitch: 0.0, left_elbow_pitch: 0.0}}
    - {label: pull-up, move_time: 3.0, rest_time: 2.0, posture: {
        right_elbow_pitch: -90.0, left_elbow_pitch: -90.0, right_shoulder_abduction: 60.0,
        left_shoulder_abduction: 60.0, right_scapula_upward_rotation: 20.0, left_scapula_upward_rotation: 20.0}}
    - {label: pull-up down, move_time: 3.0, rest_time: 5.0, posture: {
        right_elbow_pitch: 0.0, left_elbow_pitch: 0.0, right_shoulder_abduction: 110.0,
        left_shoulder_abduction: 110.0, right_scapula_upward_rotation: 50.0, left_scapula_upward_rotation: 50.0}}
    - {label: legs raised, posture: {right_hip_flexion: 70.0, left_hip_flexion: 70.0}}
    - {label: knees bent, posture: {right_hip_flexion: 0.0, left_hip_flexion: 0.0, right_knee_flexion: 90.0,
                                    left_knee_flexion: 90.0}}
    - {label: straight, rest_time: 6.9, posture: {right_knee_flexion: 0.0, left_knee_flexion: 0.0}}
sim_parameters:
  model_error_scale: 1.0
  control_rate: 250.0
recorder_parameters:
  keep_every: 10
  # What the analysis reads (and /clock, which the sim waits for the recorder on); the per-tick tension
  # targets and currents are left out: the recorder receives every message of a recorded topic, and on 2
  # cores it slowed the 116-muscle graph.
  topics: [/muscle_states, /ground_truth/joint_states, /estimated_joint_states, /target_posture,
           /muscle_stiffness, /clock, /diagnostics]
analysis:
  heat_threshold_kgf: 30.0
  figure: dangling
  exertion_labels: [pull-up]
  pose_tolerance_deg: 15.0
  video: {views: [front, side]}   # as the 14-minute run's, at the speed of the motion
