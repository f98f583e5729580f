# ament/colcon build of the vendored geometry_msgs subset (only for a workspace without ROS's own
# geometry_msgs: remove COLCON_IGNORE first). pronk's own build does not use this file; see idl/CMakeLists.txt.
cmake_minimum_required(VERSION 3.8)
project(geometry_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Point.msg"
  "msg/Pose.msg"
  "msg/Quaternion.msg"
  "msg/Transform.msg"
  "msg/TransformStamped.msg"
  "msg/Twist.msg"
  "msg/Vector3.msg"
  "msg/Wrench.msg"
  DEPENDENCIES std_msgs 
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
