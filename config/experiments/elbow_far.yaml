# The elbow over its whole range (issue 28): from -45 deg to the flexion stop (-145 deg) and back to the
# extension stop (+5 deg), the description's joint range, with the AIC modes and MSC. Steps as the paper's
# elbow experiment (3 s move, 3 s rest).
name: elbow_far
robot_model: elbow
controllers: [jaic, jaic_intent, jaic_load, jaic_ff, jaic_predict, maic, msc]
settle_time: 1.0
target_period: 0.05
motion:
  start: {elbow_pitch: 0.0}
  move_time: 3.0
  rest_time: 3.0
  waypoints:
    - {elbow_pitch: -45.0}
    - {elbow_pitch: -145.0}
    - {elbow_pitch: 5.0}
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
