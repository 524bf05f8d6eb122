# Antagonist inhibition controller (aic_controller antagonist_inhibition). polynomial_file is set by the
# launcher ('' = fit at start-up).
antagonist_inhibition:
  ros__parameters:
    robot_model: elbow
    mode: jaic                  # jaic (the paper's rule) | jaic_intent | jaic_load | maic | msc: docs/jaic_decision.md
    stiffness: 9806.65          # N/m, k; 10 kgf/cm, our unit for the paper's k = 10
    threshold: 0.0              # C, unit of s (m/rad for jaic, m for maic)
    ramp_time: 1.0              # s, t_k of the linear K ramp
