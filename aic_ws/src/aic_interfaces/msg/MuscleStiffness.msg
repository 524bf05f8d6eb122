# Muscle stiffness decided by the antagonist inhibition controller, per muscle.
std_msgs/Header header

string[] name
# Muscle stiffness K (N/m) of muscle stiffness control; 0 for an inhibited (antagonist) muscle.
float64[] stiffness
# Target muscle length (m) from the geometric model at the target posture.
float64[] target_length
# Antagonist value s of the paper: negative for an agonist, positive for an antagonist. Its unit depends on
# the mode: m/rad for joint-based AIC (moment arm in the intended direction), m for muscle-based AIC.
float64[] s
