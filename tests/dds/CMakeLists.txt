# Foundation DDS tests: runtime unit tests, two-process integration, Cyclone DDS interop, CLI bad input.
# Every test that opens a participant runs in its own network namespace (PRONK_NETNS_WRAPPER).
if(NOT TARGET pronk::runtime)
  return()
endif()

add_executable(test_runtime_unit test_runtime_unit.cpp)
target_link_libraries(test_runtime_unit PRIVATE pronk::runtime GTest::gtest GTest::gtest_main pronk::warnings)
gtest_discover_tests(test_runtime_unit DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

add_executable(dds_peer dds_peer.cpp)
target_link_libraries(dds_peer PRIVATE pronk::runtime pronk::warnings)

add_executable(test_dds_integration test_dds_integration.cpp)
target_link_libraries(test_dds_integration PRIVATE pronk::runtime GTest::gtest pronk::warnings)
target_compile_definitions(test_dds_integration PRIVATE PRONK_DDS_PEER="$<TARGET_FILE:dds_peer>")
add_dependencies(test_dds_integration dds_peer)
# Typed endpoints and generic endpoints of the same type cannot share a process: two runs.
add_test(NAME dds_integration_typed
  COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:test_dds_integration>
          --gtest_filter=TypedRoundTrip.*:Service.*:Lifecycle.*)
add_test(NAME dds_integration_generic
  COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:test_dds_integration> --gtest_filter=Generic.*:Graph.*)
set_tests_properties(dds_integration_typed dds_integration_generic PROPERTIES TIMEOUT 120)
# Loopback-only mode (UDP 127.0.0.1 + SHM, no multicast) between the same two processes.
add_test(NAME dds_integration_localhost_only
  COMMAND ${PRONK_NETNS_WRAPPER} env PRONK_LOCALHOST_ONLY=1 $<TARGET_FILE:test_dds_integration>
          --gtest_filter=Service.EpisodeRoundTripMatchesRequestIds)
set_tests_properties(dds_integration_localhost_only PROPERTIES TIMEOUT 60)

# Bad input: invalid ROS_DOMAIN_ID -> exit code 2 with a message naming the variable.
foreach(bad abc 233 -1)
  add_test(NAME dds_bad_domain_id_${bad}
    COMMAND ${PRONK_NETNS_WRAPPER} sh -c "ROS_DOMAIN_ID=${bad} \"$0\" 2>&1; test $? -eq 2" $<TARGET_FILE:dds_peer>)
  set_tests_properties(dds_bad_domain_id_${bad} PROPERTIES
    PASS_REGULAR_EXPRESSION "ROS_DOMAIN_ID" TIMEOUT 30)
endforeach()
