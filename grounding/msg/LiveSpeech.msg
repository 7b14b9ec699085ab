# hri_msgs/msg/LiveSpeech (hri_msgs 2.3.x, ROS 2 Jazzy): one voice's speech as it is recognised,
# `incremental` while it is being heard, `final` once the recogniser settles on it.
std_msgs/Header header
string incremental
string final
float64 confidence
string locale
