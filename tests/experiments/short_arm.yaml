# A short upper-limb run for the tests: shoulder abduction to 45 deg over 2 s with the scapula held, a rest.
name: short_arm
robot_model: arm
controllers: [jaic]
settle_time: 1.5
target_period: 0.05
motion:
  start: {scapula_elevation: 0.0, scapula_abduction: 0.0, scapula_upward_rotation: 0.0,
          shoulder_abduction: 0.0, shoulder_flexion: 0.0, shoulder_rotation: 0.0, elbow_pitch: 0.0}
  move_time: 2.0
  rest_time: 1.5
  waypoints:
    - {shoulder_abduction: 45.0}
sim_parameters:
  model_error_scale: 1.0
analysis:
  heat_threshold_kgf: 30.0
  figure: all_muscles
