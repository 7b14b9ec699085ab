# hri_msgs/msg/IdsList (hri_msgs 2.3.x, ROS 2 Jazzy): the ids ROS4HRI currently tracks, e.g. the
# voices on /humans/voices/tracked.
std_msgs/Header header
string[] ids
