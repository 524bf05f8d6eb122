# Kengoro-like full body: 116 muscle modules. The pelvis floats (the body hangs from its hands on a bar);
# the trunk turns on 3 lumbar joints, the head on 3 neck joints; the two arms are models/arm.yaml and the two
# legs models/leg.yaml, the left ones mirrored (compose.py). Muscles by region: each arm 18 (girdle,
# shoulder, elbow), each leg 26, trunk 16, neck 12; 32 joints. Mass 56 kg: pelvis 8.5, trunk 17, head 4.5,
# each arm 4.0, each leg 9.0. Frames as the parts': x anterior, y left, z up; m, kg, rad.
# Dimensions, sources and the muscle table: docs/body_model.md.
name: body

# The hanging posture: each arm raised 160 deg in the frontal plane (scapula 50 deg upward, shoulder 110 deg
# abducted: the 2:1 rhythm short of both stops), elbows straight, the hands on the bar above and outside the
# shoulders. Hands are held where they are in this posture (grasps); legs and trunk straight.
calibration_posture:
  right_scapula_upward_rotation: 0.8727
  right_shoulder_abduction: 1.9199
  left_scapula_upward_rotation: 0.8727
  left_shoulder_abduction: 1.9199

grasps:
  - {name: right_hand, body: right_forearm, pos: [0.0, 0.0, -0.31]}   # the palm, at the hand sphere's centre
  - {name: left_hand, body: left_forearm, pos: [0.0, 0.0, -0.31]}

bodies:
  - name: pelvis
    parent: world
    floating: true
    pos: [0.0, 0.0, 1.0]          # origin midway between the hip joint centres
    mass: 8.5
    com: [-0.02, 0.0, 0.06]
    inertia: [0.06, 0.05, 0.06]
    shapes:
      - {type: capsule, fromto: [-0.02, -0.12, 0.08, -0.02, 0.12, 0.08], radius: 0.06}
  - name: thorax
    parent: pelvis
    pos: [-0.03, 0.0, 0.16]       # the lumbar joint (L3)
    joints:
      - name: lumbar_flexion
        axis: [0, 1, 0]           # + bends the trunk forward
        range: [-0.4363, 1.0472]  # -25 .. +60 deg
        damping: 2.0
        armature: 0.05
      - name: lumbar_lateral
        axis: [1, 0, 0]           # + bends it to the right
        range: [-0.5236, 0.5236]  # -30 .. +30 deg
        damping: 2.0
        armature: 0.05
      - name: lumbar_rotation
        axis: [0, 0, 1]           # + turns it to the left
        range: [-0.6109, 0.6109]  # -35 .. +35 deg
        damping: 2.0
        armature: 0.05
    mass: 17.0                    # thorax and abdomen
    com: [0.02, 0.0, 0.22]
    inertia: [0.35, 0.30, 0.15]
    shapes:
      - {type: capsule, fromto: [0.01, 0, 0.05, 0.01, 0, 0.45], radius: 0.11}
  - name: head
    parent: thorax
    pos: [-0.02, 0.0, 0.43]       # the neck joint (C7/T1); the head body carries the cervical spine
    joints:
      - name: neck_flexion
        axis: [0, 1, 0]           # + bends the head forward (chin down)
        range: [-0.6981, 0.6981]  # -40 .. +40 deg
        damping: 0.5
        armature: 0.01
      - name: neck_lateral
        axis: [1, 0, 0]           # + tilts it to the right
        range: [-0.5236, 0.5236]  # -30 .. +30 deg
        damping: 0.5
        armature: 0.01
      - name: neck_rotation
        axis: [0, 0, 1]           # + turns it to the left
        range: [-1.0472, 1.0472]  # -60 .. +60 deg
        damping: 0.5
        armature: 0.01
    mass: 4.5
    com: [0.03, 0.0, 0.15]
    inertia: [0.025, 0.025, 0.018]
    shapes:
      - {type: capsule, fromto: [0, 0, 0.0, 0.01, 0, 0.10], radius: 0.04}
      - {type: sphere, pos: [0.03, 0, 0.17], radius: 0.09}

parts:
  # The arm's thorax frame (origin at the sternal notch) sits 0.06 m in front of and 0.40 m above the lumbar
  # joint; its lat dorsi origin and girdle origins stay on the thorax.
  - {model: arm, prefix: right_, shared_bodies: {thorax: [0.06, 0.0, 0.40]}}
  - {model: arm, prefix: left_, mirror: true, shared_bodies: {thorax: [0.06, 0.0, 0.40]}}
  - {model: leg, prefix: right_, shared_bodies: {pelvis: [0.0, 0.0, 0.0]}}
  - {model: leg, prefix: left_, mirror: true, shared_bodies: {pelvis: [0.0, 0.0, 0.0]}}

# Trunk (pelvis to thorax, the lumbar joints) and neck (thorax to head): written for the right side, each
# also mirrored as left_<name>. Pelvis points from the mid-hip origin, thorax points from the lumbar joint,
# head points from the neck joint.
symmetric_muscles:
  - name: rectus_abdominis
    joints: [lumbar_flexion, lumbar_lateral, lumbar_rotation]
    route:
      - {body: pelvis, pos: [0.08, -0.02, 0.0]}        # pubic crest
      - {body: thorax, pos: [0.14, -0.04, 0.22]}       # 5th-7th costal cartilages
  - name: external_oblique
    joints: [lumbar_flexion, lumbar_lateral, lumbar_rotation]
    route:
      - {body: thorax, pos: [0.03, -0.13, 0.14]}       # lower ribs, lateral
      - {body: pelvis, pos: [0.09, -0.05, 0.06]}       # linea alba and iliac crest, front
  - name: internal_oblique
    joints: [lumbar_flexion, lumbar_lateral, lumbar_rotation]
    route:
      - {body: pelvis, pos: [0.0, -0.13, 0.12]}        # iliac crest
      - {body: thorax, pos: [0.11, -0.09, 0.14]}       # lower costal cartilages
  - name: iliocostalis
    joints: [lumbar_flexion, lumbar_lateral, lumbar_rotation]
    route:
      - {body: pelvis, pos: [-0.09, -0.06, 0.14]}      # iliac crest, back
      - {body: thorax, pos: [-0.08, -0.07, 0.30]}      # angles of the ribs
  - name: longissimus
    joints: [lumbar_flexion, lumbar_lateral, lumbar_rotation]
    route:
      - {body: pelvis, pos: [-0.10, -0.03, 0.10]}      # sacrum
      - {body: thorax, pos: [-0.07, -0.035, 0.32]}     # transverse processes T3-T6
  - name: multifidus
    joints: [lumbar_flexion, lumbar_lateral, lumbar_rotation]
    route:
      - {body: pelvis, pos: [-0.10, -0.015, 0.08]}     # sacrum
      - {body: thorax, pos: [-0.065, -0.005, 0.10]}    # spinous processes L1-L2
  - name: quadratus_lumborum
    joints: [lumbar_flexion, lumbar_lateral, lumbar_rotation]
    route:
      - {body: pelvis, pos: [-0.04, -0.08, 0.14]}      # iliac crest, back
      - {body: thorax, pos: [-0.04, -0.07, 0.14]}      # 12th rib
  - name: psoas_minor
    joints: [lumbar_flexion, lumbar_lateral, lumbar_rotation]
    route:
      - {body: thorax, pos: [0.0, -0.02, 0.08]}        # T12-L1 vertebral bodies
      - {body: pelvis, pos: [0.05, -0.06, 0.02]}       # iliopubic eminence
  - name: sternocleidomastoid
    joints: [neck_flexion, neck_lateral, neck_rotation]
    route:
      - {body: thorax, pos: [0.13, -0.02, 0.40]}       # manubrium and medial clavicle
      - {body: head, pos: [0.0, -0.05, 0.17]}          # mastoid process
  - name: splenius_capitis
    joints: [neck_flexion, neck_lateral, neck_rotation]
    route:
      - {body: thorax, pos: [-0.06, -0.01, 0.38]}      # spinous processes C7-T3
      - {body: head, pos: [-0.04, -0.05, 0.17]}        # mastoid, superior nuchal line
  - name: semispinalis_capitis
    joints: [neck_flexion, neck_lateral, neck_rotation]
    route:
      - {body: thorax, pos: [-0.06, -0.03, 0.34]}      # transverse processes T1-T6
      - {body: head, pos: [-0.06, -0.02, 0.16]}        # occipital bone
  - name: scalene_anterior
    joints: [neck_flexion, neck_lateral, neck_rotation]
    route:
      - {body: thorax, pos: [0.06, -0.05, 0.40]}       # first rib
      - {body: head, pos: [0.02, -0.025, 0.08]}        # transverse processes C3-C6
  - name: longissimus_capitis
    joints: [neck_flexion, neck_lateral, neck_rotation]
    route:
      - {body: thorax, pos: [-0.04, -0.04, 0.36]}      # transverse processes T1-T5
      - {body: head, pos: [-0.03, -0.05, 0.17]}        # mastoid process, back
  - name: splenius_cervicis
    joints: [neck_flexion, neck_lateral, neck_rotation]
    route:
      - {body: thorax, pos: [-0.06, -0.005, 0.32]}     # spinous processes T3-T6
      - {body: head, pos: [-0.02, -0.03, 0.10]}        # transverse processes C1-C3

actual_robot:
  # The trunk: the abdominal wires ride over the belly cover as the trunk bends forward. The arms' and legs'
  # deviations come with their parts.
  obstacles:
    - {name: abdomen_cover, body: pelvis, pos: [-0.03, 0.0, 0.16], axis: [0, 1, 0], radius: 0.12}
  wraps:
    - {muscle: right_rectus_abdominis, segment: 0, obstacle: abdomen_cover, side: [0.3, 0.0, 0.16]}
    - {muscle: left_rectus_abdominis, segment: 0, obstacle: abdomen_cover, side: [0.3, 0.0, 0.16]}
  joint_centres:
    - {joint: lumbar_flexion, pos: [0.02, 0.0, 0.03]}   # the lumbar spine bends over several vertebrae
  attachment_offset_std: 0.002
  attachment_seed: 31
