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
  coefficients: [0.2216729897715143, -0.04717974590275848, -0.013912125246519254,
    0.003287109600427405, 0.00034150978117104824, 0.00012233746493297973, 0.0002241158045595635]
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
  coefficients: [0.12976772338762277, 0.04918788679123888, -0.002856736201242341,
    -0.013346986391509875, 0.004185584710373443, 0.0002431954521015787, -0.0007381512610329134]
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
  coefficients: [0.28906670013122887, 0.0634248757259153, -0.0013350047467650394,
    -0.01796284275178221, 0.003086778116997063, 0.0011458085886728551, -0.000655058113190065]
fit_report:
  unit: m
  triceps_brachii: {rms: 3.515885485463572e-06, max: 2.784105553305105e-05}
  brachialis: {rms: 5.011303722252631e-06, max: 1.7837797242403752e-05}
  biceps_brachii: {rms: 1.7094351381313836e-06, max: 6.522050383483968e-06}
  _held_out_samples: 500
