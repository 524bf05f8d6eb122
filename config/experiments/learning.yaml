# Issue 17's learning run (docs/learning.md): the arm moves through 120 seeded random postures (not the test
# postures of shoulder and arm_raise: every joint at once, around the region those two move in) with the
# muscle-model learner on, for 5 minutes of sim time (2 s moves, 0.5 s rests; the issue's goal is stated for
# 5 minutes; 151.5 s of it took 303 s of wall time on an idle 2-core machine); then shoulder and arm_raise
# run with the learned model and with the geometric one, JAIC and MSC. The waypoints were drawn once and are
# written out here, so the file is the experiment: numpy default_rng(17); per waypoint, rng.uniform over the
# seven joints' ranges below in joint order, rounded to 0.1 deg, then scapula_upward_rotation replaced by
# shoulder_abduction / 2 + rng.uniform(-20, 20), clipped to 0..60 and rounded (the girdle rotates upwards
# with the raised arm). The first 60 are those of the first, 2.5-minute learning runs (docs/notebook.md).
#   scapula_elevation 0..25, scapula_abduction -15..15, scapula_upward_rotation 0..60, shoulder_abduction
#   0..120, shoulder_flexion -30..60, shoulder_rotation -40..40, elbow_pitch -100..0 deg.
# Why these ranges: upward rotation and abduction span what the follow-ups move through (arm_raise's 0..60 and
# 0..120; the shoulder's 0..90 lies inside); every other joint gets a band of its description range kept
# clear of its stops (elevation -10..40, scapula abduction -25..25, flexion -57..80, rotation -70..70, elbow
# -145..5). Set with the first 60 waypoints, before any learning run, and not changed since.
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
    - {scapula_elevation: 23.9, scapula_abduction: 14.6, scapula_upward_rotation: 39.8, shoulder_abduction: 95.8, shoulder_flexion: 13.7, shoulder_rotation: -25.5, elbow_pitch: -6.3}
    - {scapula_elevation: 8.2, scapula_abduction: 14.2, scapula_upward_rotation: 60.0, shoulder_abduction: 115.7, shoulder_flexion: -29.9, shoulder_rotation: -29.3, elbow_pitch: -43.1}
    - {scapula_elevation: 12.8, scapula_abduction: 8.4, scapula_upward_rotation: 14.6, shoulder_abduction: 57.8, shoulder_flexion: -10.0, shoulder_rotation: -35.7, elbow_pitch: -69.3}
    - {scapula_elevation: 15.8, scapula_abduction: 8.5, scapula_upward_rotation: 60.0, shoulder_abduction: 97.5, shoulder_flexion: 2.9, shoulder_rotation: 37.2, elbow_pitch: -40.7}
    - {scapula_elevation: 24.4, scapula_abduction: 6.7, scapula_upward_rotation: 50.8, shoulder_abduction: 96.0, shoulder_flexion: 38.5, shoulder_rotation: 34.3, elbow_pitch: -69.7}
    - {scapula_elevation: 8.6, scapula_abduction: 3.4, scapula_upward_rotation: 60.0, shoulder_abduction: 103.7, shoulder_flexion: 11.4, shoulder_rotation: 39.2, elbow_pitch: -70.9}
    - {scapula_elevation: 8.7, scapula_abduction: 3.5, scapula_upward_rotation: 0.0, shoulder_abduction: 12.6, shoulder_flexion: 31.0, shoulder_rotation: 36.0, elbow_pitch: -75.6}
    - {scapula_elevation: 1.7, scapula_abduction: 6.0, scapula_upward_rotation: 23.5, shoulder_abduction: 14.0, shoulder_flexion: -14.0, shoulder_rotation: 23.2, elbow_pitch: -60.5}
    - {scapula_elevation: 17.2, scapula_abduction: 8.4, scapula_upward_rotation: 25.2, shoulder_abduction: 47.9, shoulder_flexion: -19.8, shoulder_rotation: -28.0, elbow_pitch: -7.2}
    - {scapula_elevation: 5.5, scapula_abduction: 14.9, scapula_upward_rotation: 0.8, shoulder_abduction: 13.4, shoulder_flexion: -13.4, shoulder_rotation: -36.4, elbow_pitch: -57.2}
    - {scapula_elevation: 21.1, scapula_abduction: -9.8, scapula_upward_rotation: 19.6, shoulder_abduction: 74.8, shoulder_flexion: 4.3, shoulder_rotation: 25.9, elbow_pitch: -90.6}
    - {scapula_elevation: 13.3, scapula_abduction: -4.4, scapula_upward_rotation: 11.2, shoulder_abduction: 45.4, shoulder_flexion: 42.4, shoulder_rotation: -16.6, elbow_pitch: -0.3}
    - {scapula_elevation: 6.4, scapula_abduction: -5.4, scapula_upward_rotation: 0.0, shoulder_abduction: 6.7, shoulder_flexion: 38.8, shoulder_rotation: 25.2, elbow_pitch: -97.0}
    - {scapula_elevation: 17.2, scapula_abduction: -5.4, scapula_upward_rotation: 39.6, shoulder_abduction: 68.4, shoulder_flexion: 58.6, shoulder_rotation: -26.4, elbow_pitch: -31.0}
    - {scapula_elevation: 21.5, scapula_abduction: -11.0, scapula_upward_rotation: 27.3, shoulder_abduction: 24.1, shoulder_flexion: 25.3, shoulder_rotation: -26.3, elbow_pitch: -73.2}
    - {scapula_elevation: 20.8, scapula_abduction: -9.4, scapula_upward_rotation: 51.0, shoulder_abduction: 72.9, shoulder_flexion: -4.4, shoulder_rotation: 6.7, elbow_pitch: -8.2}
    - {scapula_elevation: 7.8, scapula_abduction: -7.5, scapula_upward_rotation: 56.8, shoulder_abduction: 101.2, shoulder_flexion: 42.5, shoulder_rotation: 1.0, elbow_pitch: -63.1}
    - {scapula_elevation: 8.2, scapula_abduction: -5.6, scapula_upward_rotation: 58.2, shoulder_abduction: 118.3, shoulder_flexion: -13.8, shoulder_rotation: 28.8, elbow_pitch: -58.5}
    - {scapula_elevation: 22.0, scapula_abduction: -4.8, scapula_upward_rotation: 39.3, shoulder_abduction: 76.3, shoulder_flexion: 11.6, shoulder_rotation: 15.1, elbow_pitch: -21.0}
    - {scapula_elevation: 16.6, scapula_abduction: -5.4, scapula_upward_rotation: 18.0, shoulder_abduction: 11.3, shoulder_flexion: 0.4, shoulder_rotation: 11.8, elbow_pitch: -73.9}
    - {scapula_elevation: 1.1, scapula_abduction: -4.3, scapula_upward_rotation: 23.1, shoulder_abduction: 58.6, shoulder_flexion: 22.7, shoulder_rotation: 34.3, elbow_pitch: -11.9}
    - {scapula_elevation: 8.3, scapula_abduction: 11.6, scapula_upward_rotation: 39.2, shoulder_abduction: 83.1, shoulder_flexion: -15.1, shoulder_rotation: -7.3, elbow_pitch: -85.0}
    - {scapula_elevation: 24.8, scapula_abduction: 0.5, scapula_upward_rotation: 23.9, shoulder_abduction: 9.8, shoulder_flexion: -6.8, shoulder_rotation: 6.9, elbow_pitch: -18.7}
    - {scapula_elevation: 16.1, scapula_abduction: 8.3, scapula_upward_rotation: 55.6, shoulder_abduction: 84.5, shoulder_flexion: 29.0, shoulder_rotation: -3.1, elbow_pitch: -83.6}
    - {scapula_elevation: 14.8, scapula_abduction: -14.1, scapula_upward_rotation: 2.0, shoulder_abduction: 40.4, shoulder_flexion: 30.5, shoulder_rotation: -29.6, elbow_pitch: -21.6}
    - {scapula_elevation: 2.6, scapula_abduction: 6.3, scapula_upward_rotation: 33.5, shoulder_abduction: 82.9, shoulder_flexion: -5.3, shoulder_rotation: -33.9, elbow_pitch: -12.2}
    - {scapula_elevation: 20.6, scapula_abduction: 6.3, scapula_upward_rotation: 31.8, shoulder_abduction: 97.2, shoulder_flexion: 43.3, shoulder_rotation: 1.9, elbow_pitch: -15.5}
    - {scapula_elevation: 19.1, scapula_abduction: -0.4, scapula_upward_rotation: 49.6, shoulder_abduction: 98.2, shoulder_flexion: -0.3, shoulder_rotation: 33.7, elbow_pitch: -8.5}
    - {scapula_elevation: 17.8, scapula_abduction: -4.2, scapula_upward_rotation: 34.3, shoulder_abduction: 97.4, shoulder_flexion: -9.1, shoulder_rotation: 20.4, elbow_pitch: -64.5}
    - {scapula_elevation: 21.1, scapula_abduction: -8.9, scapula_upward_rotation: 0.0, shoulder_abduction: 14.7, shoulder_flexion: 21.5, shoulder_rotation: 33.6, elbow_pitch: -78.0}
    - {scapula_elevation: 8.4, scapula_abduction: 3.5, scapula_upward_rotation: 27.0, shoulder_abduction: 47.0, shoulder_flexion: 31.8, shoulder_rotation: -31.0, elbow_pitch: -20.6}
    - {scapula_elevation: 20.5, scapula_abduction: 10.1, scapula_upward_rotation: 57.1, shoulder_abduction: 94.6, shoulder_flexion: 5.2, shoulder_rotation: 0.2, elbow_pitch: -41.6}
    - {scapula_elevation: 14.3, scapula_abduction: -3.0, scapula_upward_rotation: 35.5, shoulder_abduction: 102.4, shoulder_flexion: -18.8, shoulder_rotation: -12.4, elbow_pitch: -68.6}
    - {scapula_elevation: 3.2, scapula_abduction: 14.7, scapula_upward_rotation: 0.0, shoulder_abduction: 12.8, shoulder_flexion: 31.8, shoulder_rotation: 15.6, elbow_pitch: -43.4}
    - {scapula_elevation: 24.8, scapula_abduction: -12.7, scapula_upward_rotation: 35.0, shoulder_abduction: 53.9, shoulder_flexion: -5.3, shoulder_rotation: 12.4, elbow_pitch: -50.4}
    - {scapula_elevation: 19.7, scapula_abduction: 3.2, scapula_upward_rotation: 3.9, shoulder_abduction: 35.8, shoulder_flexion: -23.7, shoulder_rotation: 32.1, elbow_pitch: -47.6}
    - {scapula_elevation: 5.0, scapula_abduction: -6.7, scapula_upward_rotation: 46.0, shoulder_abduction: 84.3, shoulder_flexion: 39.1, shoulder_rotation: 25.1, elbow_pitch: -11.0}
    - {scapula_elevation: 12.5, scapula_abduction: -5.5, scapula_upward_rotation: 9.5, shoulder_abduction: 10.1, shoulder_flexion: -9.6, shoulder_rotation: -31.3, elbow_pitch: -40.5}
    - {scapula_elevation: 24.8, scapula_abduction: -5.8, scapula_upward_rotation: 3.8, shoulder_abduction: 34.3, shoulder_flexion: 35.4, shoulder_rotation: -9.7, elbow_pitch: -98.0}
    - {scapula_elevation: 4.3, scapula_abduction: 11.2, scapula_upward_rotation: 35.9, shoulder_abduction: 58.6, shoulder_flexion: 12.0, shoulder_rotation: 13.7, elbow_pitch: -17.2}
    - {scapula_elevation: 11.4, scapula_abduction: 12.6, scapula_upward_rotation: 26.7, shoulder_abduction: 38.2, shoulder_flexion: -28.8, shoulder_rotation: -14.5, elbow_pitch: -84.6}
    - {scapula_elevation: 3.3, scapula_abduction: -9.5, scapula_upward_rotation: 45.3, shoulder_abduction: 112.7, shoulder_flexion: 0.8, shoulder_rotation: -0.4, elbow_pitch: -26.9}
    - {scapula_elevation: 9.8, scapula_abduction: 5.8, scapula_upward_rotation: 60.0, shoulder_abduction: 95.4, shoulder_flexion: 57.0, shoulder_rotation: -6.8, elbow_pitch: -81.7}
    - {scapula_elevation: 1.1, scapula_abduction: -4.7, scapula_upward_rotation: 34.2, shoulder_abduction: 56.5, shoulder_flexion: 27.3, shoulder_rotation: 29.2, elbow_pitch: -48.0}
    - {scapula_elevation: 9.9, scapula_abduction: 4.0, scapula_upward_rotation: 42.9, shoulder_abduction: 100.3, shoulder_flexion: -22.2, shoulder_rotation: -8.2, elbow_pitch: -90.6}
    - {scapula_elevation: 3.5, scapula_abduction: -5.1, scapula_upward_rotation: 24.8, shoulder_abduction: 84.9, shoulder_flexion: 13.8, shoulder_rotation: -20.2, elbow_pitch: -68.3}
    - {scapula_elevation: 14.5, scapula_abduction: -6.9, scapula_upward_rotation: 21.4, shoulder_abduction: 23.0, shoulder_flexion: -7.4, shoulder_rotation: -39.4, elbow_pitch: -27.7}
    - {scapula_elevation: 18.2, scapula_abduction: 6.9, scapula_upward_rotation: 25.3, shoulder_abduction: 20.3, shoulder_flexion: 46.0, shoulder_rotation: 23.2, elbow_pitch: -43.6}
    - {scapula_elevation: 24.7, scapula_abduction: 3.5, scapula_upward_rotation: 44.2, shoulder_abduction: 75.3, shoulder_flexion: -24.4, shoulder_rotation: -32.5, elbow_pitch: -23.4}
    - {scapula_elevation: 23.2, scapula_abduction: -0.7, scapula_upward_rotation: 26.5, shoulder_abduction: 37.9, shoulder_flexion: 33.2, shoulder_rotation: -35.5, elbow_pitch: -6.6}
    - {scapula_elevation: 16.4, scapula_abduction: 7.0, scapula_upward_rotation: 30.0, shoulder_abduction: 95.4, shoulder_flexion: 0.6, shoulder_rotation: 34.5, elbow_pitch: -24.9}
    - {scapula_elevation: 8.5, scapula_abduction: -0.5, scapula_upward_rotation: 28.4, shoulder_abduction: 52.6, shoulder_flexion: -13.8, shoulder_rotation: -28.9, elbow_pitch: -29.8}
    - {scapula_elevation: 19.3, scapula_abduction: -8.1, scapula_upward_rotation: 50.2, shoulder_abduction: 84.3, shoulder_flexion: 43.6, shoulder_rotation: -36.8, elbow_pitch: -4.3}
    - {scapula_elevation: 20.3, scapula_abduction: 6.6, scapula_upward_rotation: 0.0, shoulder_abduction: 4.1, shoulder_flexion: -3.0, shoulder_rotation: -16.7, elbow_pitch: -88.5}
    - {scapula_elevation: 9.4, scapula_abduction: -13.0, scapula_upward_rotation: 16.8, shoulder_abduction: 20.6, shoulder_flexion: -9.6, shoulder_rotation: 24.2, elbow_pitch: -49.7}
    - {scapula_elevation: 4.0, scapula_abduction: -9.1, scapula_upward_rotation: 24.7, shoulder_abduction: 88.9, shoulder_flexion: 43.0, shoulder_rotation: 11.4, elbow_pitch: -38.2}
    - {scapula_elevation: 15.6, scapula_abduction: 4.7, scapula_upward_rotation: 20.2, shoulder_abduction: 10.6, shoulder_flexion: 42.5, shoulder_rotation: -38.1, elbow_pitch: -2.3}
    - {scapula_elevation: 13.1, scapula_abduction: 11.7, scapula_upward_rotation: 28.7, shoulder_abduction: 56.5, shoulder_flexion: 49.1, shoulder_rotation: -15.7, elbow_pitch: -35.5}
    - {scapula_elevation: 18.2, scapula_abduction: -3.4, scapula_upward_rotation: 0.0, shoulder_abduction: 30.5, shoulder_flexion: 33.0, shoulder_rotation: 24.6, elbow_pitch: -56.1}
    - {scapula_elevation: 12.4, scapula_abduction: 1.5, scapula_upward_rotation: 18.7, shoulder_abduction: 13.3, shoulder_flexion: -11.8, shoulder_rotation: -2.6, elbow_pitch: -30.5}
sim_parameters:
  model_error_scale: 1.0
# Exploration: the targets' muscle lengths from the geometric model, the EKF's and the Jacobian's from the model
# the learner puts in force. With the learned model's target lengths the girdle stayed where the data already
# were (scapula upward rotation never above 30 deg in 5 minutes; the learned trapezius upper 22 mm too long at
# the waypoints above 40 deg, where it had no data), and length_error_ratio came out worse: docs/learning.md,
# "The learning run's targets", and the trial in docs/notebook.md.
controller_parameters:
  target_lengths: geometric_model
learning:
  learn: true
  then: [shoulder, arm_raise]
  then_controllers: [jaic, msc]
analysis:
  heat_threshold_kgf: 30.0
  figure: all_muscles
  video: {views: [front]}
