# The paper's basic experiment of the elbow joint (Sec. 4, Fig. "Basic experiment of elbow joint"):
# elbow_pitch from 0 to -90 deg in -30 deg steps with each controller.
name: elbow
robot_model: elbow
controllers: [jaic, jaic_intent, jaic_load, jaic_ls, jaic_ff, jaic_predict, maic, msc, jsc]

# Sim time (s) with no target at the start: every muscle holds T_bias.
settle_time: 1.0
# Sim-time period (s) of the stamped targets while moving (the move is interpolated linearly).
target_period: 0.05

motion:
  start: {elbow_pitch: 0.0}        # deg; the posture the first move starts from
  move_time: 3.0                   # s, per step
  rest_time: 3.0                   # s, per step (target held)
  waypoints:                       # deg; one step per waypoint
    - {elbow_pitch: -30.0}
    - {elbow_pitch: -60.0}
    - {elbow_pitch: -90.0}

# Parameters passed to the sim for this experiment (launch_graph.sh --sim-param name:=value).
sim_parameters:
  model_error_scale: 1.0

analysis:
  # The antagonist pair: the muscles pulling one way and the other across the joint. Co-contraction is
  # min(sum of side_a tensions, sum of side_b tensions): the tension both sides pull against each other.
  antagonist_pair:
    joint: elbow_pitch
    side_a: [triceps_brachii]               # extensor
    side_b: [brachialis, biceps_brachii]    # flexors
  # Muscles drawn in the tension panels (the paper shows biceps and triceps).
  plot_muscles: [biceps_brachii, triceps_brachii]
  # Roles are judged per move against its direction; ticks within this time (s) of the start of a move
  # are not (the direction just changed).
  role_check_margin: 0.1
  heat_threshold_kgf: 30.0
