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
  coefficients: [0.21802765059790497, -0.034096750427448544, -0.027788924736678842,
    0.005384422860193583, 0.002665587273489938, 0.00028941581212213306, 0.00010200441909705047]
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
  triceps_brachii: {rms: 7.388404335420363e-08, max: 2.6972805397540434e-07}
  brachialis: {rms: 5.011303722256609e-06, max: 1.7837797242306608e-05}
  biceps_brachii: {rms: 1.7094351381314308e-06, max: 6.5220503832064125e-06}
  _held_out_samples: 500
