# MyoSuite's myoElbow (myo-sim 0.2.3, Apache-2.0; from OpenSim's Arm26): 1 hinge, 6 muscles on spatial
# tendons through 2-9 sites each, wrapping over two spheres and a cylinder. Imported as it is
# (kengoro_description.mjcf_import): the bodies, inertias, the hinge and its range from the MJCF; each tendon's
# sites are the geometric model's route; the wraps are the actual robot only (the model error is MyoSuite's own
# geometry, nothing drawn here); the MJCF's muscle actuators are replaced by Kengoro's muscle modules.
# Sign convention: the MJCF's, r_elbow_flex 0 = arm straight, positive = flexion, range 0 .. 130 deg.
# The MJCF's frames are turned into world-aligned ones: z up, the arm hanging along -z.
name: myo_elbow
mjcf_import:
  package: myo_sim
  path: models/legacy/elbow/myoelbow_1dof6muscles.xml
  module_from: elbow      # the same Kengoro muscle module drives every wire (29:1, 6 mm pulley, 55 kgf load cell)
