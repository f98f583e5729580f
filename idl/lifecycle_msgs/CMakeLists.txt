# ament/colcon build of lifecycle_msgs for ROS 2 users (drop idl/lifecycle_msgs into a workspace).
# pronk's own build does not use this file; see idl/CMakeLists.txt.
cmake_minimum_required(VERSION 3.8)
project(lifecycle_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/State.msg"
  "msg/Transition.msg"
  "srv/ChangeState.srv"
  "srv/GetState.srv"
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
