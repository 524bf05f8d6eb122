# Kengoro-like right leg: pelvis (fixed here; the body's floating root), thigh on a 3 DOF hip, shank on the
# 1 DOF knee, foot on a 2 DOF ankle, moved by 26 muscles. Used standalone and, mirrored for the left side, by
# models/body.yaml. Frames as models/arm.yaml: x anterior, y to the robot's left (medial for this right leg),
# z up; lengths in m, masses in kg, angles in rad. Proportions of a 1.6 m, 56 kg person (segment lengths
# and masses from Winter's anthropometric tables, "Biomechanics and Motor Control of Human Movement":
# thigh 0.245 H, 10.0 % of the mass; shank 0.246 H, 4.65 %; foot 1.45 %); see docs/body_model.md.
# The hip: three hinges at the femoral head centre applied in order flexion (about the pelvis' -y),
# abduction (about the flexed x), rotation (about the femur's long axis): singular at abduction = +-90 deg,
# outside the range.
name: leg
calibration_posture: {}   # every joint 0: standing straight

bodies:
  - name: pelvis
    parent: world
    pos: [0.0, 0.0, 0.0]          # origin midway between the hip joint centres
    mass: 8.5
    com: [-0.02, 0.0, 0.06]
    inertia: [0.06, 0.05, 0.06]
    shapes:
      - {type: capsule, fromto: [-0.02, -0.12, 0.08, -0.02, 0.12, 0.08], radius: 0.06}
  - name: thigh
    parent: pelvis
    pos: [0.0, -0.085, 0.0]       # hip joint: the femoral head centre
    joints:
      - name: hip_flexion
        axis: [0, -1, 0]          # + swings the thigh forward, - extension
        range: [-0.5236, 2.0944]  # -30 .. +120 deg
        damping: 1.0
        armature: 0.02
      - name: hip_abduction
        axis: [-1, 0, 0]          # + swings the thigh out (to the right), - adduction
        range: [-0.4363, 0.7854]  # -25 .. +45 deg
        damping: 1.0
        armature: 0.02
      - name: hip_rotation
        axis: [0, 0, 1]           # + internal rotation
        range: [-0.6981, 0.6981]  # -40 .. +40 deg
        damping: 1.0
        armature: 0.02
    mass: 5.6
    com: [0.0, 0.0, -0.17]
    inertia: [0.075, 0.075, 0.015]
    shapes:
      - {type: sphere, pos: [0, 0, 0], radius: 0.025}                   # femoral head
      - {type: capsule, fromto: [0, 0, -0.03, 0, 0, -0.38], radius: 0.045}
  - name: shank
    parent: thigh
    pos: [0.0, 0.0, -0.39]        # the knee axis
    joints:
      - name: knee_flexion
        axis: [0, 1, 0]           # + bends the knee (the shank swings back)
        range: [-0.0873, 2.2689]  # -5 .. +130 deg
        damping: 0.8
        armature: 0.01
    mass: 2.6
    com: [0.0, 0.0, -0.17]
    inertia: [0.035, 0.035, 0.004]
    shapes:
      - {type: capsule, fromto: [0, 0, -0.03, 0, 0, -0.37], radius: 0.035}
  - name: foot
    parent: shank
    pos: [0.0, 0.0, -0.39]        # the ankle axis
    joints:
      - name: ankle_dorsiflexion
        axis: [0, -1, 0]          # + lifts the toes, - plantarflexion
        range: [-0.7854, 0.3491]  # -45 .. +20 deg
        damping: 0.3
        armature: 0.005
      - name: ankle_inversion
        axis: [1, 0, 0]           # + turns the sole inward (medially), - eversion
        range: [-0.3491, 0.5236]  # -20 .. +30 deg
        damping: 0.3
        armature: 0.005
    mass: 0.8
    com: [0.05, 0.0, -0.05]
    inertia: [0.001, 0.004, 0.004]
    shapes:
      - {type: capsule, fromto: [-0.05, 0, -0.06, 0.17, 0, -0.06], radius: 0.03}

# Geometric model (start, relays, end; body frames). Pelvis points: ASIS (0.06, -0.11, 0.10), AIIS
# (0.05, -0.09, 0.04), pubis (0.05, -0.02, -0.03), ischial tuberosity (-0.05, -0.06, -0.07), sacrum
# (-0.10, -0.02, 0.06). Thigh: greater trochanter lateral (-y), lesser trochanter medial-back; the patella
# is a relay point on the thigh in front of the knee.
muscles:
  - name: iliacus
    joints: [hip_flexion, hip_abduction, hip_rotation]
    route:
      - {body: pelvis, pos: [0.02, -0.08, 0.10]}       # iliac fossa
      - {body: pelvis, pos: [0.05, -0.065, 0.0]}       # relay: over the pubic ramus, in front of the hip
      - {body: thigh, pos: [-0.01, 0.02, -0.07]}       # lesser trochanter
  - name: psoas_major
    joints: [hip_flexion, hip_abduction, hip_rotation]
    route:
      - {body: pelvis, pos: [-0.02, -0.03, 0.16]}      # L5 transverse process (the pelvis carries L5 here)
      - {body: pelvis, pos: [0.05, -0.06, 0.005]}      # relay: over the pubic ramus
      - {body: thigh, pos: [-0.012, 0.018, -0.065]}    # lesser trochanter
  - name: rectus_femoris
    joints: [hip_flexion, hip_abduction, hip_rotation, knee_flexion]
    route:
      - {body: pelvis, pos: [0.05, -0.09, 0.04]}       # AIIS
      - {body: thigh, pos: [0.055, 0.0, -0.37]}        # relay: the patella
      - {body: shank, pos: [0.04, 0.0, -0.06]}         # tibial tuberosity
  - name: sartorius
    joints: [hip_flexion, hip_abduction, hip_rotation, knee_flexion]
    route:
      - {body: pelvis, pos: [0.06, -0.11, 0.10]}       # ASIS
      - {body: thigh, pos: [-0.02, 0.05, -0.35]}       # relay: behind the medial condyle
      - {body: shank, pos: [0.02, 0.035, -0.07]}       # pes anserinus
  - name: tensor_fasciae_latae
    joints: [hip_flexion, hip_abduction, hip_rotation, knee_flexion]
    route:
      - {body: pelvis, pos: [0.05, -0.12, 0.09]}       # ASIS, lateral
      - {body: thigh, pos: [0.01, -0.08, -0.03]}       # relay: iliotibial band over the greater trochanter
      - {body: thigh, pos: [0.01, -0.055, -0.37]}      # relay: lateral condyle, front
      - {body: shank, pos: [0.02, -0.035, -0.04]}      # Gerdy's tubercle
  - name: gluteus_maximus_upper
    joints: [hip_flexion, hip_abduction, hip_rotation]
    route:
      - {body: pelvis, pos: [-0.11, -0.05, 0.10]}      # posterior ilium
      - {body: thigh, pos: [-0.035, -0.065, -0.05]}    # relay: behind the greater trochanter
      - {body: thigh, pos: [-0.025, -0.035, -0.10]}    # gluteal tuberosity
  - name: gluteus_maximus_lower
    joints: [hip_flexion, hip_abduction, hip_rotation]
    route:
      - {body: pelvis, pos: [-0.12, -0.01, 0.0]}       # sacrum and coccyx
      - {body: thigh, pos: [-0.03, -0.035, -0.13]}     # gluteal tuberosity
  - name: gluteus_medius
    joints: [hip_flexion, hip_abduction, hip_rotation]
    route:
      - {body: pelvis, pos: [-0.02, -0.13, 0.12]}      # iliac crest, outer lip
      - {body: thigh, pos: [0.02, -0.075, -0.02]}      # greater trochanter
  - name: gluteus_minimus
    joints: [hip_flexion, hip_abduction, hip_rotation]
    route:
      - {body: pelvis, pos: [0.03, -0.12, 0.08]}       # outer ilium, front and low
      - {body: thigh, pos: [0.035, -0.065, -0.01]}     # greater trochanter, front
  - name: adductor_longus
    joints: [hip_flexion, hip_abduction, hip_rotation]
    route:
      - {body: pelvis, pos: [0.05, -0.02, -0.03]}      # pubis
      - {body: thigh, pos: [-0.01, 0.005, -0.22]}      # linea aspera, middle
  - name: adductor_magnus
    joints: [hip_flexion, hip_abduction, hip_rotation]
    route:
      - {body: pelvis, pos: [-0.03, -0.04, -0.07]}     # ischiopubic ramus
      - {body: thigh, pos: [-0.01, 0.025, -0.35]}      # adductor tubercle
  - name: gracilis
    joints: [hip_flexion, hip_abduction, hip_rotation, knee_flexion]
    route:
      - {body: pelvis, pos: [0.04, -0.01, -0.05]}      # pubis, inferior ramus
      - {body: thigh, pos: [-0.02, 0.05, -0.36]}       # relay: behind the medial condyle
      - {body: shank, pos: [0.015, 0.035, -0.07]}      # pes anserinus
  - name: semitendinosus
    joints: [hip_flexion, hip_abduction, hip_rotation, knee_flexion]
    route:
      - {body: pelvis, pos: [-0.05, -0.06, -0.07]}     # ischial tuberosity
      - {body: thigh, pos: [-0.05, 0.03, -0.35]}       # relay: behind the medial condyle
      - {body: shank, pos: [-0.01, 0.03, -0.07]}       # medial tibia, back
  - name: semimembranosus
    joints: [hip_flexion, hip_abduction, hip_rotation, knee_flexion]
    route:
      - {body: pelvis, pos: [-0.045, -0.065, -0.07]}   # ischial tuberosity
      - {body: thigh, pos: [-0.045, 0.02, -0.35]}      # relay
      - {body: shank, pos: [-0.025, 0.03, -0.03]}      # medial condyle of the tibia, back
  - name: biceps_femoris_long
    joints: [hip_flexion, hip_abduction, hip_rotation, knee_flexion]
    route:
      - {body: pelvis, pos: [-0.05, -0.065, -0.075]}   # ischial tuberosity
      - {body: thigh, pos: [-0.045, -0.03, -0.35]}     # relay: behind the lateral condyle
      - {body: shank, pos: [-0.015, -0.04, -0.04]}     # fibular head
  - name: biceps_femoris_short
    joints: [knee_flexion]
    route:
      - {body: thigh, pos: [-0.025, -0.01, -0.22]}     # linea aspera, lower
      - {body: thigh, pos: [-0.045, -0.035, -0.35]}    # relay
      - {body: shank, pos: [-0.015, -0.042, -0.045]}   # fibular head
  - name: vastus_lateralis
    joints: [knee_flexion]
    route:
      - {body: thigh, pos: [0.0, -0.035, -0.08]}       # greater trochanter, below
      - {body: thigh, pos: [0.055, -0.01, -0.37]}      # relay: the patella
      - {body: shank, pos: [0.04, -0.005, -0.06]}      # tibial tuberosity
  - name: vastus_medialis
    joints: [knee_flexion]
    route:
      - {body: thigh, pos: [0.0, 0.02, -0.15]}         # linea aspera, medial lip
      - {body: thigh, pos: [0.055, 0.01, -0.37]}       # relay: the patella
      - {body: shank, pos: [0.04, 0.005, -0.06]}       # tibial tuberosity
  - name: gastrocnemius_medial
    joints: [knee_flexion, ankle_dorsiflexion, ankle_inversion]
    route:
      - {body: thigh, pos: [-0.035, 0.03, -0.34]}      # medial condyle, back
      - {body: shank, pos: [-0.05, 0.02, -0.15]}       # relay: the calf
      - {body: foot, pos: [-0.06, 0.0, -0.04]}         # calcaneus (Achilles tendon)
  - name: gastrocnemius_lateral
    joints: [knee_flexion, ankle_dorsiflexion, ankle_inversion]
    route:
      - {body: thigh, pos: [-0.035, -0.03, -0.34]}     # lateral condyle, back
      - {body: shank, pos: [-0.05, -0.02, -0.15]}      # relay: the calf
      - {body: foot, pos: [-0.06, -0.005, -0.04]}      # calcaneus
  - name: soleus
    joints: [ankle_dorsiflexion, ankle_inversion]
    route:
      - {body: shank, pos: [-0.025, -0.01, -0.10]}     # soleal line, fibula head
      - {body: shank, pos: [-0.05, 0.0, -0.29]}        # relay: the Achilles tendon
      - {body: foot, pos: [-0.06, 0.005, -0.045]}      # calcaneus
  - name: tibialis_anterior
    joints: [ankle_dorsiflexion, ankle_inversion]
    route:
      - {body: shank, pos: [0.03, -0.02, -0.12]}       # lateral tibia, front
      - {body: shank, pos: [0.04, 0.005, -0.36]}       # relay: the extensor retinaculum
      - {body: foot, pos: [0.05, 0.03, -0.03]}         # medial cuneiform
  - name: extensor_digitorum_longus
    joints: [ankle_dorsiflexion, ankle_inversion]
    route:
      - {body: shank, pos: [0.02, -0.035, -0.10]}      # lateral tibial condyle, fibula front
      - {body: shank, pos: [0.04, -0.01, -0.365]}      # relay: the extensor retinaculum
      - {body: foot, pos: [0.14, -0.02, -0.05]}        # toes 2-5 (the toes are part of the foot here)
  - name: tibialis_posterior
    joints: [ankle_dorsiflexion, ankle_inversion]
    route:
      - {body: shank, pos: [-0.02, 0.0, -0.15]}        # interosseous membrane, back
      - {body: shank, pos: [-0.025, 0.035, -0.37]}     # relay: behind the medial malleolus
      - {body: foot, pos: [0.035, 0.035, -0.04]}       # navicular
  - name: peroneus_longus
    joints: [ankle_dorsiflexion, ankle_inversion]
    route:
      - {body: shank, pos: [-0.01, -0.04, -0.05]}      # fibular head
      - {body: shank, pos: [-0.03, -0.04, -0.375]}     # relay: behind the lateral malleolus
      - {body: foot, pos: [0.06, 0.015, -0.065]}       # first metatarsal, under the sole
  - name: peroneus_brevis
    joints: [ankle_dorsiflexion, ankle_inversion]
    route:
      - {body: shank, pos: [-0.01, -0.04, -0.20]}      # fibula, lower
      - {body: shank, pos: [-0.028, -0.04, -0.37]}     # relay: behind the lateral malleolus
      - {body: foot, pos: [0.08, -0.045, -0.04]}       # fifth metatarsal base

# How the actual leg differs from the geometric model (scaled by model_error_scale), as the arm's:
# wires that the model runs straight ride over the covers of the femoral head, the knee and the heel, the
# peroneus longus runs through the cuboid's groove under the foot, and the knee rolls as it bends (its
# centre of rotation moves back and up on the femoral condyles; one fixed shifted centre stands for it).
actual_robot:
  obstacles:
    - {name: femoral_head_cover, type: sphere, body: thigh, pos: [0.0, 0.0, 0.0], radius: 0.04}
    - {name: knee_anterior_cover, body: thigh, pos: [0.0, 0.0, -0.39], axis: [0, 1, 0], radius: 0.035}
    - {name: knee_posterior_cover, body: thigh, pos: [0.0, 0.0, -0.39], axis: [0, 1, 0], radius: 0.045}
    - {name: heel_cover, body: foot, pos: [0.0, 0.0, 0.0], axis: [0, 1, 0], radius: 0.045}
  wraps:
    - {muscle: iliacus, segment: 1, obstacle: femoral_head_cover, side: [0.12, -0.085, 0.0], side_body: pelvis}
    - {muscle: psoas_major, segment: 1, obstacle: femoral_head_cover, side: [0.12, -0.085, 0.0], side_body: pelvis}
    - {muscle: rectus_femoris, segment: 1, obstacle: knee_anterior_cover, side: [0.1, 0.0, -0.39]}
    - {muscle: vastus_lateralis, segment: 1, obstacle: knee_anterior_cover, side: [0.1, 0.0, -0.39]}
    - {muscle: vastus_medialis, segment: 1, obstacle: knee_anterior_cover, side: [0.1, 0.0, -0.39]}
    - {muscle: gastrocnemius_medial, segment: 0, obstacle: knee_posterior_cover, side: [-0.1, 0.0, -0.39]}
    - {muscle: gastrocnemius_lateral, segment: 0, obstacle: knee_posterior_cover, side: [-0.1, 0.0, -0.39]}
    - {muscle: semitendinosus, segment: 1, obstacle: knee_posterior_cover, side: [-0.1, 0.0, -0.39]}
    - {muscle: soleus, segment: 1, obstacle: heel_cover, side: [-0.1, 0.0, 0.0]}
  guides:
    - {muscle: peroneus_longus, segment: 1, body: foot, pos: [0.03, -0.035, -0.06]}  # cuboid groove
  joint_centres:
    - {joint: knee_flexion, pos: [-0.01, 0.0, 0.015]}
  attachment_offset_std: 0.002
  attachment_seed: 23

# Muscle module: as the arm's.
module:
  gear_ratio: 29.0
  gear_efficiency: 0.8
  pulley_radius: 0.006
  torque_constant: 0.0255
  rotor_inertia: 1.2e-6
  motor_viscous_friction: 2.0e-6
  max_current: 10.0
  winding_resistance: 1.0
  wire_axial_stiffness: 2.0e4
  wire_damping_ratio: 0.3
  load_cell_limit: 539.3
  load_cell_noise: 0.5
  encoder_resolution: 1.0e-6
  ambient_temperature: 25.0
  thermal_resistance: 2.0
  thermal_time_constant: 300.0
  tension_limit: 490.3
  derating_start_temperature: 60.0
  derating_end_temperature: 80.0
  route_friction: 5.0
