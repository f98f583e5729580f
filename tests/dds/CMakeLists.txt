# Foundation DDS tests: runtime unit tests, two-process integration, Cyclone DDS interop, CLI bad input.
# Every test that opens a participant runs in its own network namespace (PRONK_NETNS_WRAPPER).
if(NOT TARGET pronk::services)
  pronk_test_dependency_missing("tests/dds: pronk::services missing (every DDS foundation test)")
  return()
endif()

add_executable(test_runtime_unit test_runtime_unit.cpp)
target_link_libraries(test_runtime_unit PRIVATE pronk::services GTest::gtest GTest::gtest_main pronk::warnings)
gtest_discover_tests(test_runtime_unit DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

add_executable(dds_peer dds_peer.cpp)
target_link_libraries(dds_peer PRIVATE pronk::services pronk::warnings)

add_executable(test_dds_integration test_dds_integration.cpp)
target_link_libraries(test_dds_integration PRIVATE pronk::services GTest::gtest pronk::warnings)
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

# Bad input: invalid ROS_DOMAIN_ID -> exit code 2 AND a message naming the variable. Both are
# checked by the shell (a PASS_REGULAR_EXPRESSION would make ctest ignore the exit code).
foreach(bad abc 233 -1)
  add_test(NAME dds_bad_domain_id_${bad}
    COMMAND ${PRONK_NETNS_WRAPPER} sh -c
            "out=$(ROS_DOMAIN_ID=${bad} \"$0\" 2>&1); rc=$?; echo \"$out\"; echo \"exit code $rc\"; test $rc -eq 2 && echo \"$out\" | grep -q ROS_DOMAIN_ID"
            $<TARGET_FILE:dds_peer>)
  set_tests_properties(dds_bad_domain_id_${bad} PROPERTIES TIMEOUT 30)
endforeach()

# CLI: dispatcher, launch, topic (needs tools/cli).
add_executable(dds_talker dds_talker.cpp)
target_link_libraries(dds_talker PRIVATE pronk::services pronk::warnings)
add_executable(dds_listen dds_listen.cpp)
target_link_libraries(dds_listen PRIVATE pronk::services pronk::warnings)
add_test(NAME dds_discovery_range
  COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/discovery_range.sh
          $<TARGET_FILE:dds_talker> $<TARGET_FILE:dds_listen>)
set_tests_properties(dds_discovery_range PROPERTIES TIMEOUT 120)
if(TARGET pronk_cli AND TARGET pronk_launch AND TARGET pronk_topic)
  add_test(NAME cli_pronk_launch_topic
    COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh
            $<TARGET_FILE_DIR:pronk_cli> $<TARGET_FILE:dds_talker>)
  set_tests_properties(cli_pronk_launch_topic PROPERTIES TIMEOUT 120)
else()
  pronk_test_dependency_missing("tests/dds: pronk, pronk-launch or pronk-topic missing (cli_pronk_launch_topic)")
endif()

# The loopback XML profile for rclpy users must load and give a working participant.
add_test(NAME dds_integration_xml_profile
  COMMAND ${PRONK_NETNS_WRAPPER} env FASTRTPS_DEFAULT_PROFILES_FILE=${CMAKE_SOURCE_DIR}/config/dds/localhost_only.xml
          $<TARGET_FILE:test_dds_integration> --gtest_filter=Service.PlanReplyWithLargeSequences)
set_tests_properties(dds_integration_xml_profile PROPERTIES TIMEOUT 60 FAIL_REGULAR_EXPRESSION "XMLPARSER|Error")

# Cyclone DDS interop: idlc types from the same rosidl IDL, subscriber in C.
find_package(CycloneDDS QUIET)
find_program(PRONK_IDLC idlc)
if(CycloneDDS_FOUND AND PRONK_IDLC AND PRONK_IDL_ROOT)
  set(cy_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone_gen)
  # pronk_msgs/JointState (pronk's own topic) and sensor_msgs/JointState (/joint_states).
  set(cy_idl pronk_msgs/msg/JointState builtin_interfaces/msg/Time std_msgs/msg/Header
             sensor_msgs/msg/JointState)
  set(cy_src)
  set(cy_cmds)
  set(cy_deps)
  foreach(t IN LISTS cy_idl)
    list(APPEND cy_src ${cy_dir}/${t}.c)
    list(APPEND cy_deps ${PRONK_MSG_SOURCE_DIR}/${t}.msg)
    list(APPEND cy_cmds COMMAND ${PRONK_IDLC} -t -Wno-implicit-extensibility -I ${PRONK_IDL_ROOT}
         -b ${PRONK_IDL_ROOT} -o ${cy_dir} ${PRONK_IDL_ROOT}/${t}.idl)
  endforeach()
  add_custom_command(
    OUTPUT ${cy_src}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cy_dir}
    ${cy_cmds}
    DEPENDS pronk_msgs_generate ${cy_deps}
    COMMENT "idlc: Cyclone DDS C types for the interop test"
    VERBATIM)
  add_executable(cyclone_sub cyclone_sub.c ${cy_src})
  target_include_directories(cyclone_sub PRIVATE ${cy_dir})
  target_link_libraries(cyclone_sub PRIVATE CycloneDDS::ddsc m)
  add_test(NAME dds_cyclone_interop
    COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_interop.sh
            $<TARGET_FILE:dds_talker> $<TARGET_FILE:cyclone_sub> ${CMAKE_SOURCE_DIR}/config/dds/cyclonedds_localhost.xml)
  set_tests_properties(dds_cyclone_interop PROPERTIES TIMEOUT 60)

  # ros_discovery_info read by Cyclone (idlc types): Jazzy's 16-byte Gid as translated, and a
  # copy of the IDL with Humble's 24-byte Gid.
  set(rdc_idl rmw_dds_common/msg/Gid rmw_dds_common/msg/NodeEntitiesInfo
              rmw_dds_common/msg/ParticipantEntitiesInfo)
  set(h24_root ${CMAKE_CURRENT_BINARY_DIR}/idl_gid24)
  set(h24_idl)
  foreach(t IN LISTS rdc_idl)
    list(APPEND h24_idl ${h24_root}/${t}.idl)
  endforeach()
  add_custom_command(
    OUTPUT ${h24_idl}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${h24_root}/rmw_dds_common/msg
    COMMAND sed -e s/16/24/g ${PRONK_IDL_ROOT}/rmw_dds_common/msg/Gid.idl > ${h24_root}/rmw_dds_common/msg/Gid.idl
    COMMAND ${CMAKE_COMMAND} -E copy ${PRONK_IDL_ROOT}/rmw_dds_common/msg/NodeEntitiesInfo.idl
            ${PRONK_IDL_ROOT}/rmw_dds_common/msg/ParticipantEntitiesInfo.idl ${h24_root}/rmw_dds_common/msg/
    DEPENDS pronk_msgs_generate ${PRONK_MSG_SOURCE_DIR}/rmw_dds_common/msg/Gid.msg
    COMMENT "Humble (24-byte Gid) copy of rmw_dds_common IDL")
  foreach(g 16 24)
    if(g EQUAL 16)
      set(root ${PRONK_IDL_ROOT})
    else()
      set(root ${h24_root})
    endif()
    set(out ${CMAKE_CURRENT_BINARY_DIR}/cyclone_gid${g})
    set(src)
    set(cmds)
    foreach(t IN LISTS rdc_idl)
      list(APPEND src ${out}/${t}.c)
      list(APPEND cmds COMMAND ${PRONK_IDLC} -t -Wno-implicit-extensibility -I ${root} -b ${root}
           -o ${out} ${root}/${t}.idl)
    endforeach()
    add_custom_command(
      OUTPUT ${src}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
      ${cmds}
      DEPENDS pronk_msgs_generate ${h24_idl}
      COMMENT "idlc: rmw_dds_common C types (${g}-byte Gid)"
      VERBATIM)
    add_executable(cyclone_discovery_gid${g} cyclone_discovery.c ${src})
    target_include_directories(cyclone_discovery_gid${g} PRIVATE ${out})
    target_compile_definitions(cyclone_discovery_gid${g} PRIVATE GID_SIZE=${g})
    target_link_libraries(cyclone_discovery_gid${g} PRIVATE CycloneDDS::ddsc)
  endforeach()
  add_executable(dds_graph_peer dds_graph_peer.cpp)
  target_link_libraries(dds_graph_peer PRIVATE pronk::services pronk::warnings)
  add_test(NAME dds_discovery_info
    COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/discovery_info.sh
            $<TARGET_FILE:dds_graph_peer> $<TARGET_FILE:dds_talker>
            $<TARGET_FILE:cyclone_discovery_gid16> $<TARGET_FILE:cyclone_discovery_gid24>
            ${CMAKE_SOURCE_DIR}/config/dds/cyclonedds_localhost.xml)
  set_tests_properties(dds_discovery_info PROPERTIES TIMEOUT 120)
  add_test(NAME dds_ros_args
    COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/ros_args.sh
            $<TARGET_FILE:dds_graph_peer> $<TARGET_FILE:dds_talker>
            $<TARGET_FILE:cyclone_discovery_gid16> ${CMAKE_SOURCE_DIR}/config/dds/cyclonedds_localhost.xml)
  set_tests_properties(dds_ros_args PROPERTIES TIMEOUT 90)
  add_test(NAME dds_executables_ros_args
    COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/executables_ros_args.sh
            ${CMAKE_BINARY_DIR}/bin $<TARGET_FILE:cyclone_discovery_gid16>
            ${CMAKE_SOURCE_DIR}/config/dds/cyclonedds_localhost.xml)
  set_tests_properties(dds_executables_ros_args PROPERTIES TIMEOUT 120)
else()
  pronk_test_dependency_missing("tests/dds: Cyclone DDS (cyclonedds-dev, cyclonedds-tools) or idlc not found (dds_cyclone_interop)")
endif()

# 1 s smoke run of the latency benchmark (the real run is >= 10 s per row, see docs/runtime.md).
if(TARGET bench_dds_latency)
  add_test(NAME dds_bench_latency_smoke
    COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:bench_dds_latency> --duration 1)
  set_tests_properties(dds_bench_latency_smoke PROPERTIES TIMEOUT 90)
else()
  pronk_test_dependency_missing("tests/dds: bench_dds_latency missing (dds_bench_latency_smoke)")
endif()
