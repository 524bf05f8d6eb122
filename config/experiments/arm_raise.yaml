# The paper's arm raise (Sec. 5): the scapula rotates upward 60 deg while the shoulder abducts 120 deg
# (the 2:1 scapulohumeral rhythm), raising the arm to 180 deg, then lowers it. Paper (real Kengoro): 55 kgf
# (the load cell saturating; really 60-70 kgf) with MSC, 45 kgf with AIC; in MSC the trapezius upper
# saturates, in AIC subscapularis and infraspinatus are inhibited.
name: arm_raise
robot_model: arm
controllers: [jaic, jaic_intent, jaic_load, jaic_ls, jaic_predict, maic, msc, jsc]
settle_time: 1.5
target_period: 0.05
motion:
  start: {scapula_elevation: 0.0, scapula_abduction: 0.0, scapula_upward_rotation: 0.0,
          shoulder_abduction: 0.0, shoulder_flexion: 0.0, shoulder_rotation: 0.0, elbow_pitch: 0.0}
  move_time: 6.0
  rest_time: 3.0
  waypoints:
    - {scapula_upward_rotation: 60.0, shoulder_abduction: 120.0}   # raise to 180 deg
    - {scapula_upward_rotation: 0.0, shoulder_abduction: 0.0}      # lower
sim_parameters:
  model_error_scale: 1.0
analysis:
  heat_threshold_kgf: 30.0
  paper_peak_kgf: {msc: 55, aic: 45}   # real Kengoro (Sec. 5), set against ours in the summary
  figure: all_muscles
  # MSC stalls half-way up: compare the peaks also over the abduction every controller reached.
  common_range_joint: shoulder_abduction
  # The paper's figures show the raise from the front and from the side.
  video: {views: [front, side]}
