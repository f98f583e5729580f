# Safety suite (watchdog, e-stop, profile limits against any message): unit tests of the limits in
# virtual time, the bridge node in process (latched e-stop -> no motor frame), and a replay of
# every hostile-message repro against pronk-hw-bridge (virtual and sim backends) and
# pronk-sim-node, published by an ordinary DDS participant. DDS tests run in their own network
# namespace (PRONK_NETNS_WRAPPER).
if(NOT TARGET pronk::hw_bridge)
  return()
endif()

pronk_add_gtest(test_safety_unit SOURCES test_safety_unit.cpp LIBS pronk::hw_bridge TIMEOUT 120)
target_compile_definitions(test_safety_unit PRIVATE PRONK_HW_CONFIG_DIR="${CMAKE_SOURCE_DIR}/hw_bridge/config")

# Benchmark (make bench): cost of the profile acceptance test at the limits.
add_executable(bench_feedforward_check bench_feedforward_check.cpp)
target_link_libraries(bench_feedforward_check PRIVATE pronk::common pronk::warnings)

if(NOT TARGET pronk_hw_bridge_node OR NOT TARGET pronk-hw-bridge)
  return()
endif()

add_executable(test_safety_bridge_node test_safety_bridge_node.cpp)
target_link_libraries(test_safety_bridge_node PRIVATE pronk::testing pronk_hw_bridge_node GTest::gtest GTest::gtest_main pronk::warnings)
target_compile_definitions(test_safety_bridge_node PRIVATE PRONK_HW_CONFIG_DIR="${CMAKE_SOURCE_DIR}/hw_bridge/config")
add_test(NAME safety_bridge_node COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:test_safety_bridge_node>)
set_tests_properties(safety_bridge_node PROPERTIES TIMEOUT 180 LABELS "safety")

if(TARGET pronk-sim-node AND TARGET pronk_hw_bridge_sim)
  add_executable(test_safety_replay test_safety_replay.cpp)
  target_link_libraries(test_safety_replay PRIVATE pronk::services pronk::msgs pronk::testing GTest::gtest GTest::gtest_main pronk::warnings)
  target_compile_definitions(test_safety_replay PRIVATE
    PRONK_HW_BRIDGE="$<TARGET_FILE:pronk-hw-bridge>" PRONK_SIM_NODE="$<TARGET_FILE:pronk-sim-node>"
    PRONK_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PRONK_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(test_safety_replay pronk-hw-bridge pronk-sim-node)
  # One ctest entry per plant: each runs every repro in its own network namespace.
  foreach(plant bridge_virtual bridge_sim sim_node)
    add_test(NAME safety_replay_${plant}
      COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:test_safety_replay> --gtest_filter=*/${plant})
    set_tests_properties(safety_replay_${plant} PROPERTIES TIMEOUT 600 LABELS "safety")
  endforeach()
endif()
