# The top of the paper's arm raise for the graph test of the rest there (docs/jaic_decision.md, "The raised
# arm at rest"): the scapula rotates upward 60 deg while the shoulder abducts 120 deg, in 4 s (arm_raise's
# 6 s, faster), then a 3 s rest at the top, where gravity topples the arm in shoulder flexion.
name: short_arm_raise
robot_model: arm
controllers: [jaic, jaic_predict]
settle_time: 1.0
target_period: 0.05
motion:
  start: {scapula_elevation: 0.0, scapula_abduction: 0.0, scapula_upward_rotation: 0.0,
          shoulder_abduction: 0.0, shoulder_flexion: 0.0, shoulder_rotation: 0.0, elbow_pitch: 0.0}
  move_time: 4.0
  rest_time: 3.0
  waypoints:
    - {scapula_upward_rotation: 60.0, shoulder_abduction: 120.0}
sim_parameters:
  model_error_scale: 1.0
analysis:
  heat_threshold_kgf: 30.0
  figure: all_muscles
