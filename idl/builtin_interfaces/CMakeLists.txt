# ament/colcon build of builtin_interfaces for ROS 2 users (drop idl/builtin_interfaces into a workspace).
# pronk's own build does not use this file; see idl/CMakeLists.txt.
cmake_minimum_required(VERSION 3.8)
project(builtin_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Duration.msg"
  "msg/Time.msg"
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
