# Motor current command for each muscle module. header.stamp is the stamp of the MuscleState this command answers.
std_msgs/Header header

string[] name
# Motor current (A); positive winds the wire in (pulls).
float64[] current
