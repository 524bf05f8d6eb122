# A short flexion and extension for the tests: 0 to -90 deg in 1.5 s, then back to -30 deg in 0.75 s
# (80 deg/s, the way gravity pulls), each with a 1 s rest. The roles of the extension are the reverse of
# the flexion's: the triceps becomes the agonist.
name: short_elbow_extend
robot_model: elbow
controllers: [jaic]
settle_time: 0.2
target_period: 0.05
motion:
  start: {elbow_pitch: 0.0}
  move_time: 1.5
  rest_time: 1.0
  waypoints:
    - {posture: {elbow_pitch: -90.0}, label: flexion}
    - {posture: {elbow_pitch: -30.0}, move_time: 0.75, label: extension}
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
