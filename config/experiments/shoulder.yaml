# The paper's shoulder experiment (Sec. 5, "Achievement of wide range upper limb motion"): shoulder
# abduction, then adduction, with the scapula held. Paper (real Kengoro): maximum tension 43 kgf with MSC,
# 28 kgf with AIC; subscapularis and deltoid (front) high in MSC and silent in AIC.
name: shoulder
robot_model: arm
controllers: [jaic, jaic_intent, jaic_load, jaic_ls, jaic_predict, maic, msc, jsc]
settle_time: 1.5
target_period: 0.05
motion:
  start: {scapula_elevation: 0.0, scapula_abduction: 0.0, scapula_upward_rotation: 0.0,
          shoulder_abduction: 0.0, shoulder_flexion: 0.0, shoulder_rotation: 0.0, elbow_pitch: 0.0}
  move_time: 4.0
  rest_time: 3.0
  waypoints:
    - {shoulder_abduction: 90.0}     # abduction
    - {shoulder_abduction: 0.0}      # adduction
sim_parameters:
  model_error_scale: 1.0
analysis:
  heat_threshold_kgf: 30.0
  paper_peak_kgf: {msc: 43, aic: 28}   # real Kengoro (Sec. 5), set against ours in the summary
  figure: all_muscles               # the paper's layout: every muscle's tension, MSC above AIC
