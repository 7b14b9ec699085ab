# vision_msgs/msg/BoundingBox3D (vision_msgs 4.x): centre pose and full extents in metres.
geometry_msgs/Pose center
geometry_msgs/Vector3 size
