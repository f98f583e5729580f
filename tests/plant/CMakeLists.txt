# The plant contract across both plants (docs/architecture.md "Plant contract"): the same
# command / feedforward / e-stop script against the sim node and the bridge on emulated drives.
if(NOT TARGET pronk_hw_bridge_node OR NOT TARGET pronk::sim_node)
  pronk_test_dependency_missing("tests/plant: pronk_hw_bridge_node or pronk::sim_node missing (plant_contract)")
  return()
endif()
add_executable(test_plant_contract test_plant_contract.cpp)
target_link_libraries(test_plant_contract PRIVATE pronk::testing pronk::sim_node pronk_hw_bridge_node
  GTest::gtest GTest::gtest_main pronk::warnings)
target_compile_definitions(test_plant_contract PRIVATE PRONK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PRONK_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME plant_contract COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:test_plant_contract>)
set_tests_properties(plant_contract PROPERTIES TIMEOUT 300)

# ROS 2's standard topics from both plant nodes (/joint_states, /tf, /tf_static,
# /robot_description, /diagnostics), read back with the vendored ROS types.
add_executable(test_ros_topics test_ros_topics.cpp)
target_link_libraries(test_ros_topics PRIVATE pronk::testing pronk::sim_node pronk_hw_bridge_node
  pronk::services_ros_topics GTest::gtest GTest::gtest_main pronk::warnings)
target_compile_definitions(test_ros_topics PRIVATE PRONK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME plant_ros_topics COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:test_ros_topics>)
set_tests_properties(plant_ros_topics PROPERTIES TIMEOUT 300)
