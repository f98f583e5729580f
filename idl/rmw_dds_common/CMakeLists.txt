# ament/colcon build of the vendored rmw_dds_common subset (only for a workspace without ROS's own
# rmw_dds_common: remove COLCON_IGNORE first). pronk's own build does not use this file; see idl/CMakeLists.txt.
cmake_minimum_required(VERSION 3.8)
project(rmw_dds_common)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)


rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Gid.msg"
  "msg/NodeEntitiesInfo.msg"
  "msg/ParticipantEntitiesInfo.msg"

)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
