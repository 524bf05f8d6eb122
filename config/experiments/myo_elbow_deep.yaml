# myo_elbow beyond the paper's range: one flexion from 0 to 120 deg in 3 s (JAIC and MSC), where the
# triceps' wrap error grows to 4 mm (docs/myo_elbow_model.md); the paper's steps stop at 90 deg, where it is 0.6 mm.
name: myo_elbow_deep
robot_model: myo_elbow
controllers: [jaic, msc]

settle_time: 1.0
target_period: 0.05

motion:
  start: {r_elbow_flex: 0.0}       # deg; the posture the first move starts from
  move_time: 3.0                   # s, per step
  rest_time: 3.0                   # s, per step (target held)
  waypoints:                       # deg; one step per waypoint
    - {r_elbow_flex: 120.0}

sim_parameters:
  model_error_scale: 1.0

analysis:
  # Co-contraction is min(sum of side_a tensions, sum of side_b tensions).
  antagonist_pair:
    joint: r_elbow_flex
    side_a: [TRIlong, TRIlat, TRImed]       # extensors: the triceps heads
    side_b: [BIClong, BICshort, BRA]        # flexors: the biceps heads and the brachialis
  plot_muscles: [BIClong, TRIlong]
  role_check_margin: 0.1
  heat_threshold_kgf: 30.0
