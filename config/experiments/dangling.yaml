# The paper's last experiment (Sec. 5, "Achievement of long time dangling and pull-up"): the full body holds
# a bar and dangles for 14 minutes: three pull-ups, then poses while hanging (legs raised, knees bent, a
# stride, a twist, a side bend, a tuck, looking around). Paper (real Kengoro, AIC): the muscles did not heat
# except during the pull-ups; the elbow could not bend fully in the pull-ups because the brachialis reached
# its maximum tension. The run starts hanging (the grasp holds from the first tick; the paper's lifting of
# the bar while raising the arms is not simulated). JAIC and MSC, lockstep: each 14-minute run takes about
# 35 min on two cores; CONTROLLERS="jaic jaic_ls msc" adds the load sharing (docs/load_sharing.md;
# its last figures: docs/notebook.md, "From docs/load_sharing.md").
name: dangling
robot_model: body
controllers: [jaic, msc]
settle_time: 0.1
target_period: 0.05
motion:
  start: {right_scapula_upward_rotation: 50.0, right_shoulder_abduction: 110.0, right_elbow_pitch: 0.0,
          left_scapula_upward_rotation: 50.0, left_shoulder_abduction: 110.0, left_elbow_pitch: 0.0,
          right_hip_flexion: 0.0, left_hip_flexion: 0.0, right_knee_flexion: 0.0, left_knee_flexion: 0.0,
          right_hip_abduction: 0.0, left_hip_abduction: 0.0, lumbar_flexion: 0.0, lumbar_lateral: 0.0,
          lumbar_rotation: 0.0, neck_flexion: 0.0, neck_lateral: 0.0, neck_rotation: 0.0}
  move_time: 5.0
  rest_time: 80.0
  waypoints:
    - {label: hang, move_time: 1.0, rest_time: 20.0, posture: {right_elbow_pitch: 0.0, left_elbow_pitch: 0.0}}
    - &pull {label: pull-up 1, move_time: 3.0, rest_time: 2.0, posture: &pulled {
        right_elbow_pitch: -90.0, left_elbow_pitch: -90.0, right_shoulder_abduction: 60.0,
        left_shoulder_abduction: 60.0, right_scapula_upward_rotation: 20.0, left_scapula_upward_rotation: 20.0}}
    - &down {label: pull-up 1 down, move_time: 3.0, rest_time: 7.0, posture: &hanging {
        right_elbow_pitch: 0.0, left_elbow_pitch: 0.0, right_shoulder_abduction: 110.0,
        left_shoulder_abduction: 110.0, right_scapula_upward_rotation: 50.0, left_scapula_upward_rotation: 50.0}}
    - {<<: *pull, label: pull-up 2}
    - {<<: *down, label: pull-up 2 down}
    - {<<: *pull, label: pull-up 3}
    - {<<: *down, label: pull-up 3 down}
    - {label: legs raised, posture: {right_hip_flexion: 70.0, left_hip_flexion: 70.0}}
    - {label: knees bent, posture: {right_hip_flexion: 0.0, left_hip_flexion: 0.0, right_knee_flexion: 90.0,
                                    left_knee_flexion: 90.0}}
    - {label: straight, rest_time: 60.0, posture: {right_knee_flexion: 0.0, left_knee_flexion: 0.0}}
    - {label: stride, posture: {right_hip_flexion: 40.0, left_hip_flexion: -20.0, right_knee_flexion: 30.0,
                                left_knee_flexion: 30.0}}
    - {label: twist, posture: {right_hip_flexion: 0.0, left_hip_flexion: 0.0, right_knee_flexion: 0.0,
                               left_knee_flexion: 0.0, lumbar_rotation: 20.0, neck_rotation: 40.0}}
    - {label: side bend, posture: {lumbar_rotation: 0.0, neck_rotation: 0.0, lumbar_lateral: 15.0,
                                   neck_lateral: 15.0, right_hip_abduction: 20.0, left_hip_abduction: 20.0}}
    - {label: tuck, posture: {lumbar_lateral: 0.0, neck_lateral: 0.0, right_hip_abduction: 0.0,
                              left_hip_abduction: 0.0, right_hip_flexion: 90.0, left_hip_flexion: 90.0,
                              right_knee_flexion: 110.0, left_knee_flexion: 110.0, lumbar_flexion: 20.0}}
    - {label: look around, posture: {right_hip_flexion: 0.0, left_hip_flexion: 0.0, right_knee_flexion: 0.0,
                                     left_knee_flexion: 0.0, lumbar_flexion: 0.0, neck_rotation: -40.0,
                                     neck_flexion: 20.0}}
    - {label: straight hang, rest_time: 108.9, posture: {neck_rotation: 0.0, neck_flexion: 0.0}}
sim_parameters:
  model_error_scale: 1.0
  # 250 Hz (4 ms ticks) instead of 500: the 14 minutes take half the ticks, about 35 min of wall time per
  # controller on 2 cores; the short test version at both rates gave the same postures and peaks (35.0
  # against 37.7 kgf, the latissimus dorsi in the pull-up).
  control_rate: 250.0
recorder_parameters:
  keep_every: 10              # 50 Hz of the 500 Hz ticks: ~0.5 GB per controller instead of ~10 GB
  # What the analysis reads (and /clock, which the sim waits for the recorder on); the per-tick tension
  # targets and currents are left out: the recorder receives every message of a recorded topic, and on 2
  # cores it slowed the 116-muscle graph.
  topics: [/muscle_states, /ground_truth/joint_states, /estimated_joint_states, /target_posture,
           /muscle_stiffness, /clock, /diagnostics]
analysis:
  heat_threshold_kgf: 30.0
  figure: dangling
  exertion_labels: [pull-up]
  pose_tolerance_deg: 15.0
  # Front and side, as the paper's figures; 4x sim time: the 14 minutes in 3.5 min of video (the poses are
  # held for 80 s, a pull-up rises in 0.75 s of video).
  video: {views: [front, side], speed: 4.0}
