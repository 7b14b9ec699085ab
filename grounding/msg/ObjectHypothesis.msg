# vision_msgs/msg/ObjectHypothesis (vision_msgs 4.x): one class and its score.
string class_id
float64 score
