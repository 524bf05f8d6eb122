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
# What the driver's own protection did since the previous state, per module: a bitmask of the flags below
# (0: under current command, nothing limiting). Empty when the driver reports no status.
uint8[] status
# The firmware holds the safe tension: no command yet, or no valid command within the watchdog time.
uint8 STATUS_SAFE_HOLD=1
# Tension limiting cut the motor current (the wire was above the driver's tension limit).
uint8 STATUS_TENSION_LIMITED=2
# Over-temperature derating lowered the current limit.
uint8 STATUS_DERATED=4
