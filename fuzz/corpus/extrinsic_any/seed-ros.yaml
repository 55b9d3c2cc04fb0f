# geometry_msgs/TransformStamped: the radar frame in the camera's optical frame.
# ros2 run tf2_ros static_transform_publisher --x -0.69623715522508345 --y 0.38205528747432993 --z 0.24349041253606174 --qx 0.52269558466375277 --qy -0.51153888130796232 --qz 0.47479121562316451 --qw 0.48958206692064798 --frame-id camera --child-frame-id radar
header:
  frame_id: camera
child_frame_id: radar
transform:
  translation: {x: -0.69623715522508345, y: 0.38205528747432993, z: 0.24349041253606174}
  rotation: {x: 0.52269558466375277, y: -0.51153888130796232, z: 0.47479121562316451, w: 0.48958206692064798}
