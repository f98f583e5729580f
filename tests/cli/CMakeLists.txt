# The flags of every executable (cli_flags_test.sh): --help, exit 2 and "<program>: error:" on a
# bad command line, ranges in the messages. Inside a network namespace in case a refused command
# line would still reach DDS.
if(TARGET pronk_cli AND TARGET pronk_lifecycle AND TARGET pronk_topic AND TARGET pronk_node)
  add_test(NAME cli_flags
    COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/cli_flags_test.sh
            $<TARGET_FILE_DIR:pronk_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_flags PROPERTIES TIMEOUT 120)
else()
  pronk_test_dependency_missing("tests/cli: the operator tools are missing (cli_flags)")
endif()

# Configs through their field lists (config_overrides_test.sh): --set on every executable that
# takes a config, the resolved config beside the outputs, ROS parameters honoured or refused.
if(TARGET pronk-plan AND TARGET pronk-sim AND TARGET pronk-sim-node AND TARGET pronk-hw-bridge
   AND TARGET pronk-learn AND TARGET pronk-learner AND TARGET pronk-planner AND TARGET pronk-record
   AND TARGET pronk-foxglove)
  add_test(NAME config_overrides
    COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/config_overrides_test.sh
            $<TARGET_FILE_DIR:pronk-plan> ${CMAKE_SOURCE_DIR})
  set_tests_properties(config_overrides PROPERTIES TIMEOUT 600)
else()
  pronk_test_dependency_missing("tests/cli: an executable with a config is missing (config_overrides)")
endif()

# A node's parameters and options (node_params_test.sh): --print-config loads again, every key
# or argument a node cannot use is refused naming it.
if(TARGET pronk-planner AND TARGET pronk-sim-node AND TARGET pronk-hw-bridge AND TARGET pronk_topic)
  add_test(NAME node_params
    COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/node_params_test.sh
            $<TARGET_FILE_DIR:pronk-planner> ${CMAKE_SOURCE_DIR})
  set_tests_properties(node_params PROPERTIES TIMEOUT 300)
else()
  pronk_test_dependency_missing("tests/cli: a node is missing (node_params)")
endif()
