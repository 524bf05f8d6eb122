# A short flexion and a slow extension for the tests: 0 to -90 deg in 1.5 s, a 1 s rest, then back to
# -30 deg in 3 s (20 deg/s, the way gravity pulls) and a 0.5 s rest. The paper's rule inhibits the flexors
# that hold the forearm up while it is lowered; jaic_load keeps them as its agonists.
name: short_elbow_lower
robot_model: elbow
controllers: [jaic, jaic_load]
settle_time: 0.2
target_period: 0.05
motion:
  start: {elbow_pitch: 0.0}
  move_time: 1.5
  rest_time: 1.0
  waypoints:
    - {posture: {elbow_pitch: -90.0}, label: flexion}
    - {posture: {elbow_pitch: -30.0}, move_time: 3.0, rest_time: 0.5, label: lowering}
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
