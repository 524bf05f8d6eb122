# Issue 17's learning run (docs/learning.md): the arm moves through 60 seeded random postures (not the test
# postures of shoulder and arm_raise: every joint at once, around the region those two move in) with the
# muscle-model learner on, for 2.5 minutes of sim time (2 s moves, 0.5 s rests: a 5-minute run took over an
# hour of wall time on the shared 2-core machine); then shoulder and arm_raise run with the learned model
# and with the geometric one, JAIC and MSC. The waypoints were drawn once (numpy default_rng(17), uniform in
# the ranges below, scapula_upward_rotation = shoulder_abduction / 2 +- 20 deg clipped to 0..60) and are
# written out here, so the file is the experiment:
#   scapula_elevation 0..25, scapula_abduction -15..15, shoulder_abduction 0..120, shoulder_flexion -30..60,
#   shoulder_rotation -40..40, elbow_pitch -100..0 deg.
name: learning
robot_model: arm
controllers: [jaic]
settle_time: 1.5
target_period: 0.05
motion:
  start: {scapula_elevation: 0.0, scapula_abduction: 0.0, scapula_upward_rotation: 0.0,
          shoulder_abduction: 0.0, shoulder_flexion: 0.0, shoulder_rotation: 0.0, elbow_pitch: 0.0}
  move_time: 2.0
  rest_time: 0.5
  waypoints:
    - {scapula_elevation: 21.1, scapula_abduction: -10.2, scapula_upward_rotation: 26.6, shoulder_abduction: 44.2, shoulder_flexion: -10.7, shoulder_rotation: -9.1, elbow_pitch: -57.2}
    - {scapula_elevation: 18.4, scapula_abduction: -14.5, scapula_upward_rotation: 17.7, shoulder_abduction: 72.5, shoulder_flexion: -22.5, shoulder_rotation: 39.8, elbow_pitch: -16.8}
    - {scapula_elevation: 14.2, scapula_abduction: 3.3, scapula_upward_rotation: 8.8, shoulder_abduction: 21.5, shoulder_flexion: -15.2, shoulder_rotation: -3.0, elbow_pitch: -43.3}
    - {scapula_elevation: 23.0, scapula_abduction: 9.4, scapula_upward_rotation: 31.8, shoulder_abduction: 24.4, shoulder_flexion: 2.2, shoulder_rotation: 29.0, elbow_pitch: -65.1}
    - {scapula_elevation: 14.1, scapula_abduction: -7.9, scapula_upward_rotation: 38.8, shoulder_abduction: 79.2, shoulder_flexion: 16.3, shoulder_rotation: -17.7, elbow_pitch: -37.0}
    - {scapula_elevation: 16.3, scapula_abduction: 1.3, scapula_upward_rotation: 48.2, shoulder_abduction: 109.0, shoulder_flexion: -28.5, shoulder_rotation: -15.1, elbow_pitch: -82.9}
    - {scapula_elevation: 15.4, scapula_abduction: 1.5, scapula_upward_rotation: 29.5, shoulder_abduction: 58.7, shoulder_flexion: 45.7, shoulder_rotation: -12.2, elbow_pitch: -45.2}
    - {scapula_elevation: 0.6, scapula_abduction: -8.2, scapula_upward_rotation: 20.8, shoulder_abduction: 29.9, shoulder_flexion: -29.4, shoulder_rotation: -16.5, elbow_pitch: -62.6}
    - {scapula_elevation: 21.1, scapula_abduction: -2.5, scapula_upward_rotation: 43.0, shoulder_abduction: 62.4, shoulder_flexion: -9.2, shoulder_rotation: -24.1, elbow_pitch: -54.8}
    - {scapula_elevation: 14.8, scapula_abduction: 6.0, scapula_upward_rotation: 17.7, shoulder_abduction: 74.6, shoulder_flexion: -8.0, shoulder_rotation: -4.7, elbow_pitch: -48.6}
    - {scapula_elevation: 7.4, scapula_abduction: -4.2, scapula_upward_rotation: 49.9, shoulder_abduction: 67.5, shoulder_flexion: 19.4, shoulder_rotation: -32.8, elbow_pitch: -75.1}
    - {scapula_elevation: 11.0, scapula_abduction: -7.2, scapula_upward_rotation: 13.7, shoulder_abduction: 54.7, shoulder_flexion: 26.3, shoulder_rotation: 32.3, elbow_pitch: -45.5}
    - {scapula_elevation: 17.8, scapula_abduction: 13.1, scapula_upward_rotation: 38.7, shoulder_abduction: 79.4, shoulder_flexion: 48.7, shoulder_rotation: -27.5, elbow_pitch: -21.8}
    - {scapula_elevation: 13.8, scapula_abduction: 12.7, scapula_upward_rotation: 0.0, shoulder_abduction: 16.1, shoulder_flexion: 7.3, shoulder_rotation: 14.1, elbow_pitch: -18.8}
    - {scapula_elevation: 17.5, scapula_abduction: 0.6, scapula_upward_rotation: 25.8, shoulder_abduction: 62.3, shoulder_flexion: 10.4, shoulder_rotation: -4.5, elbow_pitch: -73.2}
    - {scapula_elevation: 19.0, scapula_abduction: -4.7, scapula_upward_rotation: 22.5, shoulder_abduction: 84.2, shoulder_flexion: 37.7, shoulder_rotation: -7.8, elbow_pitch: -82.7}
    - {scapula_elevation: 10.2, scapula_abduction: -1.0, scapula_upward_rotation: 20.9, shoulder_abduction: 12.4, shoulder_flexion: -26.1, shoulder_rotation: 30.2, elbow_pitch: -60.9}
    - {scapula_elevation: 20.8, scapula_abduction: 2.2, scapula_upward_rotation: 56.8, shoulder_abduction: 114.2, shoulder_flexion: 27.3, shoulder_rotation: -39.8, elbow_pitch: -35.9}
    - {scapula_elevation: 19.8, scapula_abduction: -4.2, scapula_upward_rotation: 14.7, shoulder_abduction: 43.8, shoulder_flexion: 22.6, shoulder_rotation: -3.9, elbow_pitch: -78.9}
    - {scapula_elevation: 1.6, scapula_abduction: 3.7, scapula_upward_rotation: 31.1, shoulder_abduction: 71.5, shoulder_flexion: -14.7, shoulder_rotation: 3.0, elbow_pitch: -74.0}
    - {scapula_elevation: 0.1, scapula_abduction: 13.8, scapula_upward_rotation: 48.1, shoulder_abduction: 68.6, shoulder_flexion: -21.5, shoulder_rotation: -29.5, elbow_pitch: -11.8}
    - {scapula_elevation: 16.8, scapula_abduction: 5.8, scapula_upward_rotation: 29.4, shoulder_abduction: 81.2, shoulder_flexion: 24.1, shoulder_rotation: -28.1, elbow_pitch: -77.1}
    - {scapula_elevation: 1.1, scapula_abduction: -2.6, scapula_upward_rotation: 60.0, shoulder_abduction: 109.0, shoulder_flexion: 26.1, shoulder_rotation: -13.3, elbow_pitch: -73.5}
    - {scapula_elevation: 22.5, scapula_abduction: 14.8, scapula_upward_rotation: 22.1, shoulder_abduction: 53.4, shoulder_flexion: 57.6, shoulder_rotation: 7.0, elbow_pitch: -19.9}
    - {scapula_elevation: 21.9, scapula_abduction: 13.9, scapula_upward_rotation: 24.3, shoulder_abduction: 40.1, shoulder_flexion: 7.7, shoulder_rotation: 37.0, elbow_pitch: -93.3}
    - {scapula_elevation: 14.4, scapula_abduction: 8.0, scapula_upward_rotation: 10.2, shoulder_abduction: 19.1, shoulder_flexion: 41.2, shoulder_rotation: 35.6, elbow_pitch: -46.1}
    - {scapula_elevation: 17.8, scapula_abduction: -9.0, scapula_upward_rotation: 0.0, shoulder_abduction: 3.0, shoulder_flexion: 26.6, shoulder_rotation: 27.4, elbow_pitch: -87.2}
    - {scapula_elevation: 6.8, scapula_abduction: 8.3, scapula_upward_rotation: 11.0, shoulder_abduction: 47.9, shoulder_flexion: 22.5, shoulder_rotation: -36.9, elbow_pitch: -62.5}
    - {scapula_elevation: 6.7, scapula_abduction: -9.9, scapula_upward_rotation: 9.9, shoulder_abduction: 4.8, shoulder_flexion: -8.0, shoulder_rotation: -22.7, elbow_pitch: -32.2}
    - {scapula_elevation: 10.2, scapula_abduction: -11.8, scapula_upward_rotation: 11.9, shoulder_abduction: 62.4, shoulder_flexion: 16.6, shoulder_rotation: -9.6, elbow_pitch: -73.0}
    - {scapula_elevation: 3.2, scapula_abduction: -10.8, scapula_upward_rotation: 11.9, shoulder_abduction: 32.6, shoulder_flexion: 8.8, shoulder_rotation: 29.2, elbow_pitch: -8.1}
    - {scapula_elevation: 14.1, scapula_abduction: 13.1, scapula_upward_rotation: 20.4, shoulder_abduction: 5.7, shoulder_flexion: 8.2, shoulder_rotation: 21.8, elbow_pitch: -60.5}
    - {scapula_elevation: 5.6, scapula_abduction: 8.3, scapula_upward_rotation: 47.7, shoulder_abduction: 80.2, shoulder_flexion: -0.6, shoulder_rotation: -15.3, elbow_pitch: -57.1}
    - {scapula_elevation: 9.2, scapula_abduction: 13.7, scapula_upward_rotation: 12.2, shoulder_abduction: 52.6, shoulder_flexion: 27.0, shoulder_rotation: -29.6, elbow_pitch: -29.8}
    - {scapula_elevation: 20.5, scapula_abduction: -13.4, scapula_upward_rotation: 37.0, shoulder_abduction: 90.8, shoulder_flexion: -11.9, shoulder_rotation: -30.4, elbow_pitch: -24.2}
    - {scapula_elevation: 12.6, scapula_abduction: -5.0, scapula_upward_rotation: 60.0, shoulder_abduction: 114.1, shoulder_flexion: -1.9, shoulder_rotation: -2.0, elbow_pitch: -63.4}
    - {scapula_elevation: 20.3, scapula_abduction: 11.0, scapula_upward_rotation: 30.9, shoulder_abduction: 75.2, shoulder_flexion: -29.0, shoulder_rotation: -17.8, elbow_pitch: -47.9}
    - {scapula_elevation: 24.7, scapula_abduction: 4.7, scapula_upward_rotation: 23.0, shoulder_abduction: 26.5, shoulder_flexion: 27.1, shoulder_rotation: -9.7, elbow_pitch: -32.8}
    - {scapula_elevation: 18.0, scapula_abduction: -6.7, scapula_upward_rotation: 9.6, shoulder_abduction: 45.3, shoulder_flexion: 22.5, shoulder_rotation: 35.4, elbow_pitch: -21.1}
    - {scapula_elevation: 19.9, scapula_abduction: -5.8, scapula_upward_rotation: 15.4, shoulder_abduction: 44.8, shoulder_flexion: 7.9, shoulder_rotation: 31.1, elbow_pitch: -39.9}
    - {scapula_elevation: 6.5, scapula_abduction: 11.8, scapula_upward_rotation: 10.0, shoulder_abduction: 14.5, shoulder_flexion: 54.3, shoulder_rotation: 15.8, elbow_pitch: -31.0}
    - {scapula_elevation: 2.1, scapula_abduction: -4.0, scapula_upward_rotation: 27.9, shoulder_abduction: 48.8, shoulder_flexion: 9.2, shoulder_rotation: 16.7, elbow_pitch: -100.0}
    - {scapula_elevation: 18.2, scapula_abduction: 7.2, scapula_upward_rotation: 0.0, shoulder_abduction: 14.6, shoulder_flexion: -18.7, shoulder_rotation: -11.3, elbow_pitch: -71.1}
    - {scapula_elevation: 6.9, scapula_abduction: -8.0, scapula_upward_rotation: 23.2, shoulder_abduction: 41.1, shoulder_flexion: 5.3, shoulder_rotation: -9.8, elbow_pitch: -22.9}
    - {scapula_elevation: 15.8, scapula_abduction: 3.7, scapula_upward_rotation: 32.4, shoulder_abduction: 69.0, shoulder_flexion: 42.7, shoulder_rotation: -7.4, elbow_pitch: -66.1}
    - {scapula_elevation: 6.7, scapula_abduction: 7.8, scapula_upward_rotation: 37.7, shoulder_abduction: 111.9, shoulder_flexion: -4.3, shoulder_rotation: 9.6, elbow_pitch: -44.6}
    - {scapula_elevation: 1.5, scapula_abduction: 6.7, scapula_upward_rotation: 43.0, shoulder_abduction: 76.5, shoulder_flexion: 16.6, shoulder_rotation: 19.3, elbow_pitch: -88.1}
    - {scapula_elevation: 13.8, scapula_abduction: -12.5, scapula_upward_rotation: 11.6, shoulder_abduction: 15.7, shoulder_flexion: 57.2, shoulder_rotation: -39.9, elbow_pitch: -81.6}
    - {scapula_elevation: 22.4, scapula_abduction: 13.5, scapula_upward_rotation: 0.0, shoulder_abduction: 13.2, shoulder_flexion: 30.0, shoulder_rotation: 32.4, elbow_pitch: -2.7}
    - {scapula_elevation: 0.6, scapula_abduction: -0.4, scapula_upward_rotation: 21.5, shoulder_abduction: 74.3, shoulder_flexion: 15.9, shoulder_rotation: 39.6, elbow_pitch: -76.1}
    - {scapula_elevation: 11.9, scapula_abduction: 12.1, scapula_upward_rotation: 19.0, shoulder_abduction: 67.2, shoulder_flexion: 55.3, shoulder_rotation: -30.9, elbow_pitch: -5.2}
    - {scapula_elevation: 1.7, scapula_abduction: -3.7, scapula_upward_rotation: 21.5, shoulder_abduction: 68.0, shoulder_flexion: -26.6, shoulder_rotation: 6.4, elbow_pitch: -85.0}
    - {scapula_elevation: 19.8, scapula_abduction: 2.6, scapula_upward_rotation: 2.1, shoulder_abduction: 5.9, shoulder_flexion: -10.1, shoulder_rotation: 38.9, elbow_pitch: -6.4}
    - {scapula_elevation: 21.9, scapula_abduction: 4.4, scapula_upward_rotation: 33.7, shoulder_abduction: 62.3, shoulder_flexion: 26.2, shoulder_rotation: 0.9, elbow_pitch: -93.7}
    - {scapula_elevation: 12.6, scapula_abduction: -1.6, scapula_upward_rotation: 36.6, shoulder_abduction: 61.3, shoulder_flexion: 47.7, shoulder_rotation: -6.2, elbow_pitch: -94.2}
    - {scapula_elevation: 22.2, scapula_abduction: -1.3, scapula_upward_rotation: 39.7, shoulder_abduction: 63.0, shoulder_flexion: -11.4, shoulder_rotation: 36.4, elbow_pitch: -67.6}
    - {scapula_elevation: 12.3, scapula_abduction: 10.8, scapula_upward_rotation: 31.0, shoulder_abduction: 67.2, shoulder_flexion: -16.1, shoulder_rotation: -8.7, elbow_pitch: -78.3}
    - {scapula_elevation: 6.6, scapula_abduction: -12.1, scapula_upward_rotation: 42.8, shoulder_abduction: 51.7, shoulder_flexion: 34.4, shoulder_rotation: -35.8, elbow_pitch: -21.2}
    - {scapula_elevation: 1.3, scapula_abduction: 6.3, scapula_upward_rotation: 2.2, shoulder_abduction: 12.9, shoulder_flexion: -29.6, shoulder_rotation: -21.9, elbow_pitch: -55.1}
    - {scapula_elevation: 1.1, scapula_abduction: 14.4, scapula_upward_rotation: 41.8, shoulder_abduction: 113.9, shoulder_flexion: 8.1, shoulder_rotation: 15.1, elbow_pitch: -59.3}
sim_parameters:
  model_error_scale: 1.0
learning:
  learn: true
  then: [shoulder, arm_raise]
  then_controllers: [jaic, msc]
analysis:
  heat_threshold_kgf: 30.0
  figure: all_muscles
  video: {views: [front]}
