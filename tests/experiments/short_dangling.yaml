# A short full-body run for the tests: hanging from the bar, the elbows bend 30 deg and straighten again.
name: short_dangling
robot_model: body
controllers: [jaic]
settle_time: 1.0
target_period: 0.05
motion:
  start: {right_elbow_pitch: 0.0, left_elbow_pitch: 0.0}
  move_time: 1.0
  rest_time: 0.5
  waypoints:
    - {right_elbow_pitch: -30.0, left_elbow_pitch: -30.0}
    - {right_elbow_pitch: 0.0, left_elbow_pitch: 0.0}
sim_parameters:
  model_error_scale: 1.0
analysis:
  heat_threshold_kgf: 30.0
  figure: all_muscles
