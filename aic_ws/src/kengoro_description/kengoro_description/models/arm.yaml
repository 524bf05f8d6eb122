# Kengoro-like right upper limb: thorax (fixed), clavicle and scapula (the shoulder girdle, 3 DOF), humerus
# on a 3 DOF glenohumeral ball joint, forearm on the 1 DOF elbow, moved by 18 muscles.
# Frames: x anterior (forward), y to the robot's left (medial for this right arm), z up. Lengths in m,
# masses in kg, angles in rad. Proportions of a 1.6 m, 56 kg person (Kengoro's size); see docs/arm_model.md.
#
# The shoulder girdle. The paper's scapula has three degrees of freedom (the SC and AC joints constrained by
# the scapula sliding on the thorax, the ST joint). Here: the clavicle turns at the SC joint
# (scapula_elevation, scapula_abduction) and the scapula turns about its own centre, the ST joint's centre
# of rotation, 0.12 m medial-posterior of the AC joint (scapula_upward_rotation): the glenoid rises, the
# inferior angle swings lateral, and the AC joint's small sliding is not modelled. (Turning about the AC
# joint instead made serratus anterior and trapezius lower downward rotators past 28-36 deg.)
# The glenohumeral joint: three hinges at the humeral head centre applied in order
# abduction (about the scapula's x), flexion (about the abducted y), rotation (about the humerus' long
# axis), an X-Y-Z Euler sequence. It is singular at flexion = +-90 deg (abduction and rotation axes align);
# the flexion range stops short of it (-57 .. +80 deg).
# Armature: 0.01 kg m^2 on the girdle and shoulder joints (bearings and cover; 7 % of the arm's ~0.13 kg m^2
# about the shoulder). The wire force reaches the skeleton explicitly once per 0.5 ms physics step; on the
# light clavicle and scapula the short, stiff wires (moment arms up to 0.13 m/rad) then ring: with no
# armature the sim diverges within 10 ms, with 0.002 kg m^2 the girdle muscles chatter between slack and
# 20-50 kgf spikes, with 0.01 kg m^2 they hold 2-5 kgf steadily (as with a 0.1 ms step and no armature).
name: arm
calibration_posture: {}   # every joint 0: girdle at rest, arm hanging, elbow straight

bodies:
  - name: thorax
    parent: world
    pos: [0.0, 0.0, 0.0]          # origin at the sternal notch, mid-line
    mass: 20.0
    com: [-0.05, 0.0, -0.15]
    inertia: [0.3, 0.25, 0.15]
    shapes:
      - {type: capsule, fromto: [-0.05, 0, 0.05, -0.05, 0, -0.35], radius: 0.11}
  - name: clavicle
    parent: thorax
    pos: [0.02, -0.02, 0.0]       # sternoclavicular (SC) joint
    joints:
      - name: scapula_elevation
        axis: [-1, 0, 0]          # + lifts the lateral end (elevation), - depression
        range: [-0.1745, 0.6981]  # -10 .. +40 deg
        damping: 0.5
        armature: 0.01          # kg m^2 (see the header)
      - name: scapula_abduction
        axis: [0, 0, 1]           # + moves the lateral end forward (protraction), - retraction
        range: [-0.4363, 0.4363]  # -25 .. +25 deg
        damping: 0.5
        armature: 0.01          # kg m^2 (see the header)
    mass: 0.3
    com: [-0.015, -0.07, 0.005]
    inertia: [0.0006, 0.0001, 0.0006]
    shapes:
      - {type: capsule, fromto: [0, 0, 0, -0.03, -0.14, 0.01], radius: 0.01}
  - name: scapula
    parent: clavicle
    pos: [-0.12, -0.08, -0.05]    # the scapula's centre: AC joint (-0.03, -0.14, 0.01) + (-0.09, 0.06, -0.06)
    joints:
      - name: scapula_upward_rotation
        axis: [-1, 0, 0]          # + turns the glenoid up (the medial border down), - downward rotation
        range: [-0.1745, 1.1345]  # -10 .. +65 deg
        damping: 0.5
        armature: 0.01          # kg m^2 (see the header)
    mass: 0.5
    com: [0.05, -0.01, 0.0]
    inertia: [0.0015, 0.0010, 0.0010]
    shapes:
      - {type: capsule, fromto: [0.09, -0.06, 0.06, 0.02, 0.03, 0.03], radius: 0.008}       # spine
      - {type: capsule, fromto: [0.03, 0.02, 0.06, 0.02, 0.01, -0.08], radius: 0.008}  # medial border
      - {type: capsule, fromto: [0.02, 0.01, -0.08, 0.09, -0.08, 0.01], radius: 0.008}  # lateral border
  - name: humerus
    parent: scapula
    pos: [0.09, -0.08, 0.025]     # glenohumeral (GH) joint: the humeral head centre (0.040 m below-lateral of AC)
    joints:
      - name: shoulder_abduction
        axis: [-1, 0, 0]          # + raises the arm sideways
        range: [-0.3491, 2.0944]  # -20 .. +120 deg: the GH share of the 180 deg raise (2:1 rhythm)
        damping: 0.3
        armature: 0.01          # kg m^2 (see the header)
      - name: shoulder_flexion
        axis: [0, -1, 0]          # + raises the arm forward
        range: [-1.0, 1.3963]     # -57 .. +80 deg (short of the singularity at 90)
        damping: 0.3
        armature: 0.01          # kg m^2 (see the header)
      - name: shoulder_rotation
        axis: [0, 0, 1]           # + internal rotation
        range: [-1.2217, 1.2217]  # -70 .. +70 deg
        damping: 0.3
        armature: 0.01          # kg m^2 (see the header)
    mass: 1.6
    com: [0.0, 0.0, -0.15]
    inertia: [0.0125, 0.0125, 0.0015]
    shapes:
      - {type: sphere, pos: [0, 0, 0], radius: 0.024}                  # humeral head
      - {type: capsule, fromto: [0, 0, -0.03, 0, 0, -0.28], radius: 0.02}
  - name: forearm
    parent: humerus
    pos: [0.0, 0.0, -0.30]        # the elbow axis
    joints:
      - name: elbow_pitch
        axis: [0, 1, 0]           # 0 straight, negative flexion (as models/elbow.yaml)
        range: [-2.5307, 0.0873]  # -145 .. +5 deg
        damping: 0.15
    mass: 1.6                     # forearm 1.15 kg + hand 0.45 kg
    com: [0.0, 0.0, -0.14]
    inertia: [0.0145, 0.0145, 0.0012]
    shapes:
      - {type: capsule, fromto: [0, 0, -0.02, 0, 0, -0.25], radius: 0.02}
      - {type: sphere, pos: [0, 0, -0.31], radius: 0.04}

# Geometric model: start point, relay points, end point (body frames), straight segments in between.
# Numbered as in the paper: #1-#7 move the scapula, #6-#15 the shoulder (#6 and #7 cross both).
muscles:
  - name: trapezius_upper             # 1
    joints: [scapula_elevation, scapula_abduction, scapula_upward_rotation]
    route:
      - {body: thorax, pos: [-0.06, -0.02, 0.12]}      # nuchal ligament, C7
      - {body: scapula, pos: [0.078, -0.065, 0.072]}  # acromion, top
  - name: trapezius_lower             # 2
    joints: [scapula_elevation, scapula_abduction, scapula_upward_rotation]
    route:
      - {body: thorax, pos: [-0.11, 0.0, -0.20]}       # spinous processes T8-T12
      - {body: scapula, pos: [-0.02, 0.04, 0.03]}     # root of the scapular spine
  - name: levator_scapulae            # 3
    joints: [scapula_elevation, scapula_abduction, scapula_upward_rotation]
    route:
      - {body: thorax, pos: [-0.03, -0.04, 0.15]}      # transverse processes C1-C4
      - {body: scapula, pos: [-0.01, 0.05, 0.06]}      # superior angle
  - name: rhomboid                    # 4
    joints: [scapula_elevation, scapula_abduction, scapula_upward_rotation]
    route:
      - {body: thorax, pos: [-0.11, 0.0, -0.04]}       # spinous processes C7-T5
      - {body: scapula, pos: [-0.025, 0.05, -0.02]}    # medial border
  - name: serratus_anterior           # 5
    joints: [scapula_elevation, scapula_abduction, scapula_upward_rotation]
    route:
      - {body: thorax, pos: [0.04, -0.13, -0.15]}      # ribs 1-8, lateral
      - {body: thorax, pos: [-0.04, -0.155, -0.15]}    # relay: along the side of the ribcage
      - {body: scapula, pos: [-0.01, 0.02, -0.08]}     # inferior angle, anterior face
  - name: pectoralis_major            # 6
    joints: [scapula_elevation, scapula_abduction, scapula_upward_rotation, shoulder_abduction,
             shoulder_flexion, shoulder_rotation]
    route:
      - {body: thorax, pos: [0.09, -0.03, -0.07]}      # sternum and medial clavicle
      - {body: humerus, pos: [0.018, 0.0, -0.08]}      # crest of the greater tubercle
  - name: latissimus_dorsi            # 7
    joints: [scapula_elevation, scapula_abduction, scapula_upward_rotation, shoulder_abduction,
             shoulder_flexion, shoulder_rotation]
    route:
      - {body: thorax, pos: [-0.12, -0.06, -0.33]}     # thoracolumbar fascia, iliac crest
      - {body: thorax, pos: [-0.09, -0.15, -0.17]}     # relay: around the back of the ribcage
      - {body: humerus, pos: [0.012, 0.016, -0.06]}    # floor of the intertubercular groove
  - name: deltoid_front               # 8
    joints: [shoulder_abduction, shoulder_flexion, shoulder_rotation]
    route:
      - {body: scapula, pos: [0.12, -0.06, 0.06]}         # lateral clavicle (carried by the scapula here)
      - {body: humerus, pos: [0.036, -0.012, -0.01]}   # relay: in front of the humeral head
      - {body: humerus, pos: [0.01, -0.018, -0.13]}    # deltoid tuberosity
  - name: deltoid_middle              # 9
    joints: [shoulder_abduction, shoulder_flexion, shoulder_rotation]
    route:
      - {body: scapula, pos: [0.09, -0.1, 0.065]}      # acromion, lateral
      - {body: humerus, pos: [0.0, -0.036, -0.05]}     # relay: over the greater tubercle, below the head
      - {body: humerus, pos: [0.0, -0.02, -0.13]}      # deltoid tuberosity
  - name: deltoid_back                # 10
    joints: [shoulder_abduction, shoulder_flexion, shoulder_rotation]
    route:
      - {body: scapula, pos: [0.05, -0.07, 0.06]}      # scapular spine
      - {body: humerus, pos: [-0.036, -0.012, -0.01]}  # relay: behind the humeral head
      - {body: humerus, pos: [-0.008, -0.018, -0.13]}  # deltoid tuberosity
  - name: supraspinatus               # 11
    joints: [shoulder_abduction, shoulder_flexion, shoulder_rotation]
    route:
      - {body: scapula, pos: [0.01, 0.01, 0.055]}    # supraspinous fossa
      - {body: humerus, pos: [0.0, -0.026, 0.024]}     # greater tubercle, top
  - name: infraspinatus               # 12
    joints: [shoulder_abduction, shoulder_flexion, shoulder_rotation]
    route:
      - {body: scapula, pos: [-0.01, 0.0, -0.02]}     # infraspinous fossa
      - {body: humerus, pos: [-0.035, 0.0, 0.0]}       # relay: over the back of the humeral head
      - {body: humerus, pos: [-0.028, -0.02, 0.0]}     # greater tubercle, back
  - name: subscapularis               # 13
    joints: [shoulder_abduction, shoulder_flexion, shoulder_rotation]
    route:
      - {body: scapula, pos: [0.005, 0.0, -0.01]}    # subscapular fossa (front face of the scapula)
      - {body: humerus, pos: [0.03, 0.016, -0.005]}    # lesser tubercle
  - name: teres_major                 # 14
    joints: [shoulder_abduction, shoulder_flexion, shoulder_rotation]
    route:
      - {body: scapula, pos: [-0.01, 0.0, -0.07]}     # inferior angle, back
      - {body: humerus, pos: [0.01, 0.016, -0.07]}     # crest of the lesser tubercle
  - name: teres_minor                 # 15
    joints: [shoulder_abduction, shoulder_flexion, shoulder_rotation]
    route:
      - {body: scapula, pos: [0.01, -0.03, -0.03]}     # lateral border
      - {body: humerus, pos: [-0.02, -0.016, -0.02]}   # greater tubercle, back, low
  - name: biceps_brachii              # 16
    joints: [shoulder_abduction, shoulder_flexion, shoulder_rotation, elbow_pitch]
    route:
      - {body: scapula, pos: [0.1, -0.08, 0.058]}    # supraglenoid tubercle (long head)
      - {body: humerus, pos: [0.026, 0.0, -0.03]}      # relay: intertubercular groove
      - {body: forearm, pos: [0.018, 0.0, -0.045]}     # radial tuberosity
# Muscles 17 and 18, triceps_brachii and brachialis, and the triceps' cover over the distal humerus are
# the elbow model's (models/elbow.yaml, docs/elbow_model.md): the humerus and forearm frames are the same.
borrow:
  - {model: elbow, muscles: [triceps_brachii, brachialis]}

# How the actual robot differs from the geometric model (scaled by model_error_scale; 0 = identical).
actual_robot:
  obstacles:
    # The humeral head (radius 0.024) in its rotator-cuff cover: the wires crossing the shoulder ride on it,
    # while the model fixes their relay points to the humerus. Every route point next to it lies at least
    # 6 mm outside (3 standard deviations of the attachment offset).
    - {name: humeral_head_cover, type: sphere, body: humerus, pos: [0.0, 0.0, 0.0], radius: 0.028}
  wraps:
    - {muscle: deltoid_middle, segment: 0, obstacle: humeral_head_cover, side: [0.0, -0.06, 0.02]}
    - {muscle: deltoid_front, segment: 0, obstacle: humeral_head_cover, side: [0.06, -0.02, 0.0]}
    - {muscle: deltoid_back, segment: 0, obstacle: humeral_head_cover, side: [-0.06, -0.02, 0.0]}
    - {muscle: supraspinatus, segment: 0, obstacle: humeral_head_cover, side: [-0.01, -0.02, 0.06]}
  # Rotator-cuff tendons that the model runs straight from the scapula to the tubercles ride, on the actual
  # robot, around the lower edge of the humeral head in its cover (the inferior capsule, 4-5 cm from the
  # head centre): the wire is held to the humerus below the head. Hanging, the guide lies next to the
  # model's line; as the arm abducts it swings up under the head and the wire lengthens where the model
  # says it hardly changes (the paper: the subscapularis "exhibits large model error").
  guides:
    - {muscle: subscapularis, segment: 0, body: humerus, pos: [0.02, 0.03, -0.03]}     # front, below the head
    - {muscle: infraspinatus, segment: 0, body: humerus, pos: [-0.02, -0.01, -0.035]}  # back, below the head
  # The scapula does not turn about a fixed point: it slides on the ribcage, and as it rotates upward its
  # instantaneous centre moves from the root of the scapular spine (early) to the AC joint (late; human:
  # Inman 1944, Bagg and Forrest 1988). The model turns it about the scapula's centre; the actual robot
  # about one fixed point standing for that path, its midpoint: halfway from the root of the spine
  # (-0.02, 0.04, 0.03) to the AC joint (0.09, -0.06, 0.06), 4.6 cm from the model's centre.
  joint_centres:
    - {joint: scapula_upward_rotation, pos: [0.035, -0.01, 0.045]}
  attachment_offset_std: 0.002
  attachment_seed: 11

# Muscle module: as the elbow's (Kengoro's sensor-driver integrated module).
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
  tension_limit: 490.3          # N, 50 kgf: the driver cuts the current above it (load cell saturates at 55)
  derating_start_temperature: 60.0  # degC, the driver's current limit starts to fall
  derating_end_temperature: 80.0    # degC, ... down to the safe-hold current
  route_friction: 5.0           # N, the wire sliding over relays, guides and covers (docs/arm_model.md)
