# pronk node runtime over Fast DDS 2.9 (docs/runtime.md).
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(OpenSSL REQUIRED)  # DDS-Security artifact checks (security.cpp)

add_library(pronk_services STATIC
  src/names.cpp
  src/qos.cpp
  src/log.cpp
  src/signals.cpp
  src/params.cpp
  src/time.cpp
  src/dds_environment.cpp
  src/dds_graph.cpp
  src/dds_context.cpp
  src/dds_node.cpp
  src/dds_endpoints.cpp
  src/dds_client.cpp
  src/dds_generic.cpp
  src/discovery_info.cpp
  src/ros_args.cpp
  src/security.cpp
  src/lifecycle.cpp
  src/convert.cpp
  src/plant_msgs.cpp
  src/plant_node.cpp)
add_library(pronk::services ALIAS pronk_services)
target_include_directories(pronk_services PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pronk_services
  PUBLIC pronk::msgs pronk::common fastrtps fastcdr Threads::Threads
  PRIVATE OpenSSL::Crypto pronk::warnings)

# ROS 2's standard robot topics of the plant nodes (/joint_states, /tf, /tf_static,
# /robot_description, /diagnostics); parses the URDF with urdfdom like pronk::sim.
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
add_library(pronk_services_ros_topics STATIC src/ros_topics.cpp)
add_library(pronk::services_ros_topics ALIAS pronk_services_ros_topics)
target_link_libraries(pronk_services_ros_topics PUBLIC pronk::services PRIVATE PkgConfig::URDFDOM pronk::warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/CMakeLists.txt)
  add_subdirectory(test)
endif()
