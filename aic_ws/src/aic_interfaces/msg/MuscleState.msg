# State of every muscle module, as its driver reports it. All arrays have one entry per name, in the same order.
std_msgs/Header header

string[] name
# Muscle length (m) from the motor encoder: the wire paid out by the pulley, calibrated so that at the
# calibration posture it equals the geometric model's length. It does not see the wire's stretch.
float64[] length
# Rate of change of length (m/s).
float64[] velocity
# Wire tension (N) from the load cell. The cell saturates at its rated load (55 kgf on Kengoro).
float64[] tension
# Module temperature (degC).
float64[] temperature
# Measured motor current (A).
float64[] current
