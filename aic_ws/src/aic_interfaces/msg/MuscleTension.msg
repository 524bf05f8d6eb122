# Target tension per muscle.
std_msgs/Header header

string[] name
# Target wire tension (N); never negative (a wire can only pull).
float64[] tension
