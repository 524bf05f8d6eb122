# The elbow's flexion stop for the tests (issues 28 and 30): 0 to the flexion stop (-145 deg) in 2 s, a 2 s
# rest (short_elbow_far without its way back to the extension stop).
name: short_elbow_flexion_stop
robot_model: elbow
controllers: [jaic_ff]
settle_time: 0.2
target_period: 0.05
motion:
  start: {elbow_pitch: 0.0}
  move_time: 2.0
  rest_time: 2.0
  waypoints:
    - {posture: {elbow_pitch: -145.0}, label: flexion stop}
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
