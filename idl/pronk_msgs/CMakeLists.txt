# ament/colcon build of pronk_msgs for ROS 2 users (drop idl/pronk_msgs into a workspace).
# pronk's own build does not use this file; see idl/CMakeLists.txt.
cmake_minimum_required(VERSION 3.8)
project(pronk_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/BaseState.msg"
  "msg/Diagnostics.msg"
  "msg/EStop.msg"
  "msg/FeedforwardProfile.msg"
  "msg/JointCommand.msg"
  "msg/JointState.msg"
  "msg/KeyValue.msg"
  "msg/LearningStatus.msg"
  "msg/Plan.msg"
  "msg/PlanParams.msg"
  "msg/SolverInfo.msg"
  "msg/StrideResult.msg"
  "srv/Episode.srv"
  "srv/PlanRequest.srv"
  DEPENDENCIES builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
