# A short elbow run for the tests: one 90 deg flexion over 2 s (the paper moves 30 deg in 3 s), a rest.
name: short_elbow
robot_model: elbow
controllers: [jaic, msc]
settle_time: 0.2
target_period: 0.05
motion:
  start: {elbow_pitch: 0.0}
  move_time: 2.0
  rest_time: 1.5
  waypoints:
    - {elbow_pitch: -90.0}
sim_parameters:
  model_error_scale: 1.0
analysis:
  antagonist_pair:
    joint: elbow_pitch
    side_a: [triceps_brachii]
    side_b: [brachialis, biceps_brachii]
  plot_muscles: [biceps_brachii, triceps_brachii]
  role_check_margin: 0.1
  heat_threshold_kgf: 30.0
