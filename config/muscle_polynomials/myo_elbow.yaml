# Muscle length polynomials of model 'myo_elbow' (degree 6), fitted to the geometric model.
# Lengths in m, angles in rad; written by MusclePolynomialModel.save.
format_version: 1
model: myo_elbow
degree: 6
joint_names: [r_elbow_flex]
scaling:
  centre: [1.134465]
  half_range: [1.134465]
  note: x = (theta - centre) / half_range, per joint in joint_names order
muscles:
- name: TRIlong
  joints: [r_elbow_flex]
  exponents:
  - [0]
  - [1]
  - [2]
  - [3]
  - [4]
  - [5]
  - [6]
  coefficients: [0.30361524743632035, 0.02324769126893694, -0.005463316293927566,
    -0.0014628856149813932, 0.0002307137680418389, -0.0005405089795948808, 0.00044908795495436984]
- name: TRIlat
  joints: [r_elbow_flex]
  exponents:
  - [0]
  - [1]
  - [2]
  - [3]
  - [4]
  - [5]
  - [6]
  coefficients: [0.1925185264673601, 0.023247691268936842, -0.005463316293927531,
    -0.001462885614981342, 0.0002307137680418389, -0.0005405089795949662, 0.0004490879549543768]
- name: TRImed
  joints: [r_elbow_flex]
  exponents:
  - [0]
  - [1]
  - [2]
  - [3]
  - [4]
  - [5]
  - [6]
  coefficients: [0.18020174931208333, 0.023247691268936842, -0.005463316293927552,
    -0.001462885614981341, 0.00023071376804184585, -0.0005405089795949748, 0.0004490879549543681]
- name: BIClong
  joints: [r_elbow_flex]
  exponents:
  - [0]
  - [1]
  - [2]
  - [3]
  - [4]
  - [5]
  - [6]
  coefficients: [0.3902483655757058, -0.0481164958401989, -0.013205703196020466, 0.005517222077835262,
    0.0018419186486185353, 0.0006655919263573336, 0.0002494541687401968]
- name: BICshort
  joints: [r_elbow_flex]
  exponents:
  - [0]
  - [1]
  - [2]
  - [3]
  - [4]
  - [5]
  - [6]
  coefficients: [0.3108950834562941, -0.048116495840198885, -0.013205703196020383,
    0.005517222077835117, 0.0018419186486185943, 0.0006655919263574093, 0.00024945416874035467]
- name: BRA
  joints: [r_elbow_flex]
  exponents:
  - [0]
  - [1]
  - [2]
  - [3]
  - [4]
  - [5]
  - [6]
  coefficients: [0.13134586242425192, -0.020389453630964463, -0.008975532893736128,
    0.0029878940734210583, 0.0009548609152269958, 5.416801150952806e-05, -2.289464492144337e-06]
fit_report:
  unit: m
  TRIlong: {rms: 3.6124663985729445e-06, max: 1.7540716034214476e-05}
  TRIlat: {rms: 3.6124663985786324e-06, max: 1.754071603413121e-05}
  TRImed: {rms: 3.612466398582531e-06, max: 1.75407160340757e-05}
  BIClong: {rms: 5.466269281906572e-07, max: 1.8031484461666913e-06}
  BICshort: {rms: 5.466269281583262e-07, max: 1.8031484467218029e-06}
  BRA: {rms: 1.145864164419143e-07, max: 5.500283993820076e-07}
  _held_out_samples: 500
