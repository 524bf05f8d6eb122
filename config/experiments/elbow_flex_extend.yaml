# The elbow flexed and extended back, at two speeds: JAIC's roles must follow the direction of each move,
# not only the first one, and hold at rest (results: docs/results.md; the modes: docs/jaic_decision.md). The postures are those the
# issue reported the old behaviour at (-110 -> -35 deg extension, rests at -80 and -110 deg). Slow moves:
# 45-50 deg in 3 s (15-17 deg/s; the paper's elbow moves 10 deg/s); fast moves: 75 deg in 1 s. The flexed
# rests hold the forearm against gravity; the extensions (to -35 deg) go the way gravity pulls.
name: elbow_flex_extend
robot_model: elbow
controllers: [jaic, jaic_intent, jaic_load, jaic_ls, jaic_ff, jaic_predict, maic, msc, jsc]
settle_time: 1.0
target_period: 0.05
motion:
  start: {elbow_pitch: 0.0}
  move_time: 3.0
  rest_time: 3.0
  waypoints:
    - {posture: {elbow_pitch: -80.0}, label: 'slow flexion to -80'}
    - {posture: {elbow_pitch: -35.0}, label: 'slow extension to -35'}
    - {posture: {elbow_pitch: -110.0}, move_time: 1.0, label: 'fast flexion to -110'}
    - {posture: {elbow_pitch: -35.0}, move_time: 1.0, label: 'fast extension to -35'}
    - {posture: {elbow_pitch: -80.0}, label: 'slow flexion to -80 again'}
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
