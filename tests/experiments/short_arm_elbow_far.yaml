# The far ends of the arm's elbow range for the tests (issue 28), the rest of the arm held at zero: 0 to the
# flexion stop (-145 deg) in 2 s, a 2 s rest, back to the extension stop (+5 deg) in 2 s, a 1.5 s rest.
name: short_arm_elbow_far
robot_model: arm
controllers: [jaic]
settle_time: 1.5
target_period: 0.05
motion:
  start: {scapula_elevation: 0.0, scapula_abduction: 0.0, scapula_upward_rotation: 0.0,
          shoulder_abduction: 0.0, shoulder_flexion: 0.0, shoulder_rotation: 0.0, elbow_pitch: 0.0}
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
  heat_threshold_kgf: 30.0
  figure: all_muscles
