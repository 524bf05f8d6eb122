# The far ends of the elbow's range for the tests (issue 28): 0 to the flexion stop (-145 deg) in 2 s, a
# 2 s rest, back to the extension stop (+5 deg) in 2 s, a 1.5 s rest.
name: short_elbow_far
robot_model: elbow
controllers: [jaic]
settle_time: 0.2
target_period: 0.05
motion:
  start: {elbow_pitch: 0.0}
  move_time: 2.0
  rest_time: 2.0
  waypoints:
    - {posture: {elbow_pitch: -145.0}, label: flexion stop}
    - {posture: {elbow_pitch: 5.0}, rest_time: 1.5, label: extension stop}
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
