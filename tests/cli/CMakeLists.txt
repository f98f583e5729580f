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
