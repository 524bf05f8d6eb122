# The paper's scapula experiment (Sec. 5): elevation, depression, upward rotation and downward rotation of
# the scapula in turn, the arm hanging. Paper (real Kengoro): maximum tension 44 kgf with MSC, 37 kgf with
# AIC; latissimus dorsi inhibited by AIC.
name: scapula
robot_model: arm
controllers: [jaic, jaic_intent, jaic_load, jaic_ls, jaic_predict, maic, msc, jsc]
settle_time: 1.5
target_period: 0.05
motion:
  start: {scapula_elevation: 0.0, scapula_abduction: 0.0, scapula_upward_rotation: 0.0,
          shoulder_abduction: 0.0, shoulder_flexion: 0.0, shoulder_rotation: 0.0, elbow_pitch: 0.0}
  move_time: 3.0
  rest_time: 2.0
  waypoints:
    - {scapula_elevation: 25.0}                                  # elevation
    - {scapula_elevation: -5.0}                                  # depression
    - {scapula_elevation: 0.0, scapula_upward_rotation: 30.0}    # upward rotation
    - {scapula_upward_rotation: -5.0}                            # downward rotation
sim_parameters:
  model_error_scale: 1.0
analysis:
  heat_threshold_kgf: 30.0
  paper_peak_kgf: {msc: 44, aic: 37}   # real Kengoro (Sec. 5), set against ours in the summary
  figure: all_muscles
