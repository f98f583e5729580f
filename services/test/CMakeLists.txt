# Runtime tests that need a private network namespace and their own process per case.
add_executable(test_runtime_xml_profile test_runtime_xml_profile.cpp)
target_link_libraries(test_runtime_xml_profile PRIVATE pronk::services pronk::testing GTest::gtest pronk::warnings)
# The XML case must not inherit a profile from the caller's environment.
add_test(NAME dds_runtime_xml_profile_udp_only
  COMMAND ${PRONK_NETNS_WRAPPER} env -u FASTRTPS_DEFAULT_PROFILES_FILE
          $<TARGET_FILE:test_runtime_xml_profile> --gtest_filter=XmlProfile.UdpOnly*)
add_test(NAME dds_runtime_xml_profile_builtin_default
  COMMAND ${PRONK_NETNS_WRAPPER} env -u FASTRTPS_DEFAULT_PROFILES_FILE
          $<TARGET_FILE:test_runtime_xml_profile> --gtest_filter=XmlProfile.BuiltinDefault*)
set_tests_properties(dds_runtime_xml_profile_udp_only dds_runtime_xml_profile_builtin_default
  PROPERTIES TIMEOUT 90)

add_executable(test_runtime_dispatch test_runtime_dispatch.cpp)
target_link_libraries(test_runtime_dispatch PRIVATE pronk::services GTest::gtest GTest::gtest_main pronk::warnings)
add_test(NAME dds_runtime_dispatch
  COMMAND ${PRONK_NETNS_WRAPPER} env PRONK_LOCALHOST_ONLY=1 $<TARGET_FILE:test_runtime_dispatch>)
set_tests_properties(dds_runtime_dispatch PROPERTIES TIMEOUT 60)
