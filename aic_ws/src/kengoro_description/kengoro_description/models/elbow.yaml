# Kengoro-like elbow: a fixed upper arm and a forearm on a 1-DOF elbow hinge, moved by three muscles.
# Frames: x anterior (forward), y to the robot's left, z up. Lengths in m, masses in kg, angles in rad.
# Elbow sign convention (as the paper's figure): 0 = arm straight down, negative = flexion
# (the forearm swings forward and up), -pi/2 = forearm horizontal pointing forward.
# Dimensions: a 1.6 m, 56 kg person (Kengoro's proportions): humerus 0.30 m, forearm 0.25 m + hand.
name: elbow
calibration_posture: {elbow_pitch: 0.0}

bodies:
  - name: humerus
    parent: world
    pos: [0.0, 0.0, 0.0]          # the shoulder; the upper arm is fixed in this model
    mass: 1.6
    com: [0.0, 0.0, -0.15]
    inertia: [0.0125, 0.0125, 0.0015]
    shapes:
      - {type: capsule, fromto: [0, 0, -0.02, 0, 0, -0.28], radius: 0.025}
  - name: forearm
    parent: humerus
    pos: [0.0, 0.0, -0.30]        # the elbow axis
    joints:
      - name: elbow_pitch
        axis: [0, 1, 0]
        range: [-2.5307, 0.0873]  # -145 deg .. +5 deg
        damping: 0.15             # N m s/rad, joint friction of the bearing and the foam cover
    mass: 1.6                     # forearm 1.15 kg + hand 0.45 kg
    com: [0.0, 0.0, -0.14]
    inertia: [0.0145, 0.0145, 0.0012]
    shapes:
      - {type: capsule, fromto: [0, 0, -0.02, 0, 0, -0.25], radius: 0.02}
      - {type: sphere, pos: [0, 0, -0.31], radius: 0.04}

# Geometric model: start point, relay points, end point of each wire, straight segments in between.
# The elbow experiment of the paper uses start and end points only; the triceps has one relay (docs).
muscles:
  - name: triceps_brachii
    joints: [elbow_pitch]
    route:
      - {body: humerus, pos: [-0.010, 0.0, -0.12]}    # medial head, back of the humerus
      # relay: where the tendon leaves the humerus over the olecranon fossa: the point of the straight
      # line at 0 deg that is 50 mm from the axis (9 mm outside the cover: 3 attachment-offset SDs), 57 deg
      # behind the vertical. Without it the line from the medial head to the olecranon crosses the axis at
      # -111.6 deg and the model's triceps flexes the elbow beyond (docs/elbow_model.md, "Why the triceps
      # has a relay").
      - {body: humerus, pos: [-0.042, 0.0, -0.273]}
      - {body: forearm, pos: [-0.045, 0.0, 0.015]}   # olecranon, behind and above the axis
  - name: brachialis
    joints: [elbow_pitch]
    route:
      - {body: humerus, pos: [0.022, 0.0, -0.17]}
      - {body: forearm, pos: [0.014, 0.0, -0.035]}   # coronoid process of the ulna
  - name: biceps_brachii
    joints: [elbow_pitch]
    route:
      - {body: humerus, pos: [0.030, 0.0, -0.01]}
      - {body: forearm, pos: [0.018, 0.0, -0.045]}   # radial tuberosity

# How the actual robot differs from the geometric model (scaled by model_error_scale; 0 = identical).
actual_robot:
  # Wires cling around the structure (bone plus foam cover) where the model's straight segment sinks into
  # it. Each obstacle is a cylinder (axis along the joint axis) fixed to a body; a muscle lists the obstacles
  # it wraps over between two consecutive route points, with a side site outside the cylinder telling
  # MuJoCo which side the wire passes. The radius scales with model_error_scale.
  obstacles:
    # Distal humerus (trochlea, radius 0.022) inside a 0.019 m foam cover: the triceps wire rides over it.
    - {name: elbow_posterior_cover, body: humerus, pos: [0.0, 0.0, -0.30], axis: [0, 1, 0], radius: 0.041}
  wraps:
    - {muscle: triceps_brachii, segment: 1, obstacle: elbow_posterior_cover, side: [-0.06, 0.0, -0.30]}
  # Attachment points of the real robot are off the drawing by a few millimetres: each route point moves by
  # a normal random offset with this standard deviation (m) per axis, drawn from attachment_seed.
  attachment_offset_std: 0.003
  attachment_seed: 7

# Muscle module (Kengoro's sensor-driver integrated module; the same for every muscle here).
module:
  gear_ratio: 29.0
  gear_efficiency: 0.8          # forward efficiency of the gear head
  pulley_radius: 0.006          # m
  torque_constant: 0.0255       # N m/A, brushless DC motor
  rotor_inertia: 1.2e-6         # kg m^2 (rotor plus pulley, motor side)
  motor_viscous_friction: 2.0e-6  # N m s/rad, motor side
  max_current: 10.0             # A, driver limit
  winding_resistance: 1.0       # ohm, for the thermal model
  wire_axial_stiffness: 2.0e4   # N, E*A of the Dyneema wire: stiffness = E*A / wire length
  wire_damping_ratio: 0.3       # of the wire-spring/module-inertia mode
  load_cell_limit: 539.3        # N, 55 kgf: the tension measurement unit saturates here
  load_cell_noise: 0.5          # N, standard deviation
  encoder_resolution: 1.0e-6    # m of wire per count
  ambient_temperature: 25.0     # degC
  thermal_resistance: 2.0       # K/W, housing to ambient
  thermal_time_constant: 300.0  # s
  tension_limit: 490.3          # N, 50 kgf: the driver cuts the current above it (load cell saturates at 55)
  derating_start_temperature: 60.0  # degC, the driver's current limit starts to fall
  derating_end_temperature: 80.0    # degC, ... down to the safe-hold current
