# Geometric model server (aic_controller geometric_model_server): exact straight-segment model.
geometric_model_server:
  ros__parameters:
    robot_model: elbow
