# The `pronk` command and its foundation subcommands (pronk-launch, pronk-topic).
add_executable(pronk_cli app/pronk.cpp)
set_target_properties(pronk_cli PROPERTIES OUTPUT_NAME pronk)
target_link_libraries(pronk_cli PRIVATE pronk::common pronk::warnings)

add_library(pronk_cli_launch_file STATIC src/launch_file.cpp)
target_include_directories(pronk_cli_launch_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pronk_cli_launch_file PUBLIC yaml-cpp PRIVATE pronk::common pronk::warnings)
add_executable(pronk_launch app/launch.cpp)
set_target_properties(pronk_launch PROPERTIES OUTPUT_NAME pronk-launch)
target_link_libraries(pronk_launch PRIVATE pronk_cli_launch_file yaml-cpp pronk::common pronk::warnings)
pronk_add_gtest(test_launch_file SOURCES test/test_launch_file.cpp LIBS pronk_cli_launch_file)

if(TARGET pronk::services)
  add_executable(pronk_topic app/topic.cpp)
  set_target_properties(pronk_topic PROPERTIES OUTPUT_NAME pronk-topic)
  target_link_libraries(pronk_topic PRIVATE pronk::services pronk::warnings)
endif()

# `pronk security`: SROS2-compatible keystore tools (OpenSSL, tinyxml2; docs/security.md).
find_package(OpenSSL REQUIRED)
find_package(tinyxml2 REQUIRED)
add_library(pronk_cli_security_keystore STATIC src/security_keystore.cpp)
target_include_directories(pronk_cli_security_keystore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pronk_cli_security_keystore PRIVATE OpenSSL::Crypto tinyxml2::tinyxml2 pronk::common pronk::warnings)
add_executable(pronk_security app/security.cpp)
set_target_properties(pronk_security PROPERTIES OUTPUT_NAME pronk-security)
target_link_libraries(pronk_security PRIVATE pronk_cli_security_keystore pronk::common pronk::warnings)

# YAML -> CDR for any registered type (pronk topic pub, service call, estop).
if(TARGET pronk::services)
  add_library(pronk_cli_msgyaml STATIC src/msg_yaml.cpp)
  target_include_directories(pronk_cli_msgyaml PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(pronk_cli_msgyaml PUBLIC pronk::msgs yaml-cpp PRIVATE pronk::warnings)
  target_link_libraries(pronk_topic PRIVATE pronk_cli_msgyaml)
  if(TARGET GTest::gtest)
    pronk_add_gtest(test_msg_yaml SOURCES test/test_msg_yaml.cpp LIBS pronk_cli_msgyaml)
  endif()
endif()

# Operator tools without ROS 2: pronk lifecycle, pronk estop, pronk service (docs/tools.md).
if(TARGET pronk::services)
  foreach(tool lifecycle estop service)
    add_executable(pronk_${tool} app/${tool}.cpp)
    set_target_properties(pronk_${tool} PROPERTIES OUTPUT_NAME pronk-${tool})
    target_link_libraries(pronk_${tool} PRIVATE pronk::services pronk_cli_msgyaml pronk::warnings)
  endforeach()
endif()
# `pronk node list|info` reads ros_discovery_info (the runtime's discovery_info.hpp, #15 goal 2):
# built once the runtime has it.
if(TARGET pronk::services AND EXISTS ${CMAKE_SOURCE_DIR}/services/include/pronk/services/discovery_info.hpp)
  add_executable(pronk_node app/node.cpp)
  set_target_properties(pronk_node PROPERTIES OUTPUT_NAME pronk-node)
  target_link_libraries(pronk_node PRIVATE pronk::services pronk::warnings)
endif()
if(TARGET pronk_lifecycle AND TARGET pronk-hw-bridge)
  add_test(NAME cli_operator_tools
    COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/test/operator_tools_test.sh
            $<TARGET_FILE_DIR:pronk_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_operator_tools PROPERTIES TIMEOUT 240)
else()
  pronk_test_dependency_missing("tools/cli: pronk-hw-bridge missing (cli_operator_tools)")
endif()
if(TARGET pronk_topic)
  add_test(NAME cli_launch_ros2_format
    COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/test/launch_ros2_test.sh
            $<TARGET_FILE_DIR:pronk_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_launch_ros2_format PROPERTIES TIMEOUT 180)
endif()
