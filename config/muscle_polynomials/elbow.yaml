# Muscle length polynomials of model 'elbow' (degree 6), fitted to the geometric model.
# Lengths in m, angles in rad; written by MusclePolynomialModel.save.
format_version: 1
model: elbow
degree: 6
joint_names: [elbow_pitch]
scaling:
  centre: [-1.2217]
  half_range: [1.309]
  note: x = (theta - centre) / half_range, per joint in joint_names order
muscles:
- name: triceps_brachii
  joints: [elbow_pitch]
  exponents:
  - [0]
  - [1]
  - [2]
  - [3]
  - [4]
  - [5]
  - [6]
  coefficients: [0.20709175562752716, -0.036652534162501166, -0.021372010535563105,
    0.006706408879412779, 0.002694029597322437, 0.0002261278609044123, 2.6127391849271424e-05]
- name: brachialis
  joints: [elbow_pitch]
  exponents:
  - [0]
  - [1]
  - [2]
  - [3]
  - [4]
  - [5]
  - [6]
  coefficients: [0.12976772338762277, 0.049187886791238894, -0.002856736201242302,
    -0.01334698639150981, 0.0041855847103733695, 0.00024319545210160423, -0.0007381512610328763]
- name: biceps_brachii
  joints: [elbow_pitch]
  exponents:
  - [0]
  - [1]
  - [2]
  - [3]
  - [4]
  - [5]
  - [6]
  coefficients: [0.28906670013122887, 0.06342487572591532, -0.0013350047467649295,
    -0.017962842751782115, 0.0030867781169969777, 0.0011458085886729248, -0.0006550581131899765]
fit_report:
  unit: m
  triceps_brachii: {rms: 3.6857370254000167e-07, max: 1.931807813021491e-06}
  brachialis: {rms: 5.011303722256609e-06, max: 1.7837797242306608e-05}
  biceps_brachii: {rms: 1.7094351381314308e-06, max: 6.5220503832064125e-06}
  _held_out_samples: 500
