# A short myo_elbow run for the tests (MyoSuite's myoElbow, imported): one 90 deg flexion over 2 s, a rest.
name: short_myo_elbow
robot_model: myo_elbow
controllers: [jaic, msc]
settle_time: 0.2
target_period: 0.05
motion:
  start: {r_elbow_flex: 0.0}
  move_time: 2.0
  rest_time: 1.5
  waypoints:
    - {r_elbow_flex: 90.0}
sim_parameters:
  model_error_scale: 1.0
analysis:
  antagonist_pair:
    joint: r_elbow_flex
    side_a: [TRIlong, TRIlat, TRImed]
    side_b: [BIClong, BICshort, BRA]
  plot_muscles: [BIClong, TRIlong]
  role_check_margin: 0.1
  heat_threshold_kgf: 30.0
