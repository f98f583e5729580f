# ament/colcon build of rosgraph_msgs for ROS 2 users (drop idl/rosgraph_msgs into a workspace).
# pronk's own build does not use this file; see idl/CMakeLists.txt.
cmake_minimum_required(VERSION 3.8)
project(rosgraph_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Clock.msg"
  DEPENDENCIES builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
