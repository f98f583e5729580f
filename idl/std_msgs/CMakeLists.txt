# ament/colcon build of the vendored std_msgs subset (only for a workspace without ROS's own
# std_msgs: remove COLCON_IGNORE first). pronk's own build does not use this file; see idl/CMakeLists.txt.
cmake_minimum_required(VERSION 3.8)
project(std_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Bool.msg"
  "msg/Empty.msg"
  "msg/Float64.msg"
  "msg/Header.msg"
  "msg/String.msg"
  DEPENDENCIES builtin_interfaces 
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
