# A short learning run for the tests (issue 17): the arm moves through three postures with the muscle-model
# learner on; a held-out window of 1.5 s (45 frames) lets it accept models within the run's seconds.
name: short_learning
robot_model: arm
controllers: [jaic]
settle_time: 1.0
target_period: 0.05
motion:
  start: {scapula_elevation: 0.0, scapula_abduction: 0.0, scapula_upward_rotation: 0.0,
          shoulder_abduction: 0.0, shoulder_flexion: 0.0, shoulder_rotation: 0.0, elbow_pitch: 0.0}
  move_time: 1.5
  rest_time: 0.5
  waypoints:
    - {scapula_upward_rotation: 15.0, shoulder_abduction: 40.0, shoulder_flexion: 20.0, elbow_pitch: -40.0}
    - {scapula_upward_rotation: 5.0, shoulder_abduction: 20.0, shoulder_rotation: 20.0, elbow_pitch: -70.0}
    - {scapula_upward_rotation: 20.0, shoulder_abduction: 50.0, shoulder_flexion: -10.0, elbow_pitch: -20.0}
sim_parameters:
  model_error_scale: 1.0
learning:
  learn: true
  held_out: 45
analysis:
  heat_threshold_kgf: 30.0
  figure: all_muscles
