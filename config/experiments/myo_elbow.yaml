# The paper's elbow experiment (Sec. 4, Fig. "Basic experiment of elbow joint") on MyoSuite's myoElbow,
# imported from myo-sim (models/myo_elbow.yaml, docs/myo_elbow_model.md). The same range as the paper's
# 0 to -90 deg in 30 deg steps, in the model's own sign convention: flexion is positive, 0 = arm straight.
name: myo_elbow
robot_model: myo_elbow
controllers: [jaic, maic, msc, jsc]

# Sim time (s) with no target at the start: every muscle holds T_bias.
settle_time: 1.0
# Sim-time period (s) of the stamped targets while moving (the move is interpolated linearly).
target_period: 0.05

motion:
  start: {r_elbow_flex: 0.0}       # deg; the posture the first move starts from
  move_time: 3.0                   # s, per step
  rest_time: 3.0                   # s, per step (target held)
  waypoints:                       # deg; one step per waypoint
    - {r_elbow_flex: 30.0}
    - {r_elbow_flex: 60.0}
    - {r_elbow_flex: 90.0}

# The actual robot is the MJCF's own wrapped model (scale 1: the wrap radii as MyoSuite has them).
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
