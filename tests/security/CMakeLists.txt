# DDS-Security end to end (docs/security.md): keystore from config/security, enforcement,
# tampered artifacts, strategies, Cyclone interop on unprotected states. Network namespace.
if(NOT TARGET pronk::services OR NOT TARGET pronk_security)
  return()
endif()
add_executable(security_probe security_probe.cpp)
target_link_libraries(security_probe PRIVATE pronk::services pronk::testing pronk::warnings)

set(sec_script ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh)
set(sec_bin $<TARGET_FILE_DIR:security_probe>)
foreach(scenario keystore tampered strategy)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${scenario})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME security_${scenario}
    COMMAND ${PRONK_NETNS_WRAPPER} ${sec_script} ${scenario} ${work} ${CMAKE_SOURCE_DIR} ${sec_bin})
  set_tests_properties(security_${scenario} PROPERTIES TIMEOUT 120)
endforeach()

if(TARGET pronk-hw-bridge AND TARGET pronk-sim-node)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/enforce)
  file(MAKE_DIRECTORY ${work})
  add_test(NAME security_enforce
    COMMAND ${PRONK_NETNS_WRAPPER} ${sec_script} enforce ${work} ${CMAKE_SOURCE_DIR} ${sec_bin})
  set_tests_properties(security_enforce PROPERTIES TIMEOUT 300)
endif()

if(TARGET cyclone_sub AND TARGET dds_talker)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/cyclone)
  file(MAKE_DIRECTORY ${work})
  add_test(NAME security_cyclone_interop
    COMMAND ${PRONK_NETNS_WRAPPER} ${sec_script} cyclone ${work} ${CMAKE_SOURCE_DIR} ${sec_bin}
            $<TARGET_FILE:dds_talker> $<TARGET_FILE:cyclone_sub> ${CMAKE_SOURCE_DIR}/config/dds/cyclonedds_localhost.xml)
  set_tests_properties(security_cyclone_interop PROPERTIES TIMEOUT 120)
endif()

# 1 s smoke run of the security latency comparison (real run: docs/security.md).
if(TARGET bench_dds_latency)
  add_test(NAME security_bench_latency_smoke
    COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/bench_security_latency.sh
            ${sec_bin} ${CMAKE_SOURCE_DIR} 1)
  set_tests_properties(security_bench_latency_smoke PROPERTIES TIMEOUT 120)
endif()

add_executable(test_security_unit test_security_unit.cpp)
target_link_libraries(test_security_unit PRIVATE pronk::services GTest::gtest GTest::gtest_main pronk::warnings)
target_compile_definitions(test_security_unit PRIVATE PRONK_SECURITY_TOOL="$<TARGET_FILE:pronk_security>")
add_dependencies(test_security_unit pronk_security)
gtest_discover_tests(test_security_unit DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
