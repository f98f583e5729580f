# Hardware bridge: MIT-protocol CAN actuators over SocketCAN, with an
# in-process virtual bus and actuator emulator for tests.

# pronk::hw_bridge_can: codec, pure functions.
add_library(pronk_hw_bridge_can src/can_codec.cpp)
add_library(pronk::hw_bridge_can ALIAS pronk_hw_bridge_can)
target_include_directories(pronk_hw_bridge_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pronk_hw_bridge_can PRIVATE pronk::warnings)

# pronk::hw_bridge: transports, emulator, bridge core, calibration, loop driver.
add_library(pronk_hw_bridge
  src/virtual_bus.cpp
  src/socketcan.cpp
  src/emulator.cpp
  src/bridge.cpp
  src/calibration.cpp
  src/rt_loop.cpp)
add_library(pronk::hw_bridge ALIAS pronk_hw_bridge)
target_include_directories(pronk_hw_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pronk_hw_bridge PUBLIC pronk::hw_bridge_can pronk::common Threads::Threads PRIVATE pronk::warnings)

add_executable(pronk-can-emulator app/pronk_can_emulator.cpp)
target_link_libraries(pronk-can-emulator PRIVATE pronk::hw_bridge pronk::warnings)

# SocketCAN end-to-end check run inside the QEMU VM (hw_bridge/test).
add_executable(pronk-hw-vmcheck app/pronk_hw_vmcheck.cpp)
target_link_libraries(pronk-hw-vmcheck PRIVATE pronk::hw_bridge pronk::warnings)

add_executable(bench_hw_bridge bench/bench_hw_bridge.cpp)
target_link_libraries(bench_hw_bridge PRIVATE pronk::hw_bridge pronk::warnings)

pronk_add_gtest(test_hw_codec SOURCES test/test_codec.cpp LIBS pronk::hw_bridge_can TIMEOUT 120)
pronk_add_gtest(test_hw_bridge
  SOURCES test/test_virtual_bus.cpp test/test_emulator.cpp test/test_bridge.cpp test/test_calibration.cpp
          test/test_bridge_faults.cpp
  LIBS pronk::hw_bridge TIMEOUT 300)
target_compile_definitions(test_hw_bridge PRIVATE PRONK_HW_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

# Real SocketCAN inside a QEMU (TCG) VM booting the Debian kernel.
add_test(NAME hw_bridge_vmtest
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/run_vmtest.sh
          $<TARGET_FILE:pronk-can-emulator> $<TARGET_FILE:pronk-hw-vmcheck>
          ${CMAKE_CURRENT_SOURCE_DIR}/config/vcan_4bus.yaml)
set_tests_properties(hw_bridge_vmtest PROPERTIES TIMEOUT 240 LABELS "slow;vm")

# Hardware-in-the-loop against the pronk::sim plant (when the sim component is built).
if(TARGET pronk::sim)
  add_library(pronk_hw_bridge_sim src/sim_plant.cpp)
  target_link_libraries(pronk_hw_bridge_sim PUBLIC pronk::hw_bridge pronk::sim PRIVATE pronk::warnings)
  pronk_add_gtest(test_hw_bridge_sim SOURCES test/test_hw_bridge_sim.cpp LIBS pronk_hw_bridge_sim TIMEOUT 300)
else()
  pronk_test_dependency_missing("hw_bridge: pronk::sim missing (test_hw_bridge_sim)")
endif()

# Phase 2: the DDS node (needs the runtime and messages).
if(TARGET pronk::services)
  add_library(pronk_hw_bridge_node node/hw_bridge_node.cpp)
  target_include_directories(pronk_hw_bridge_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
  target_link_libraries(pronk_hw_bridge_node PUBLIC pronk::hw_bridge pronk::services PRIVATE pronk::services_ros_topics pronk::warnings)
  if(TARGET pronk_hw_bridge_sim)
    target_link_libraries(pronk_hw_bridge_node PRIVATE pronk_hw_bridge_sim)
    target_compile_definitions(pronk_hw_bridge_node PRIVATE PRONK_HW_HAVE_SIM=1)
  endif()
  add_executable(pronk-hw-bridge node/pronk_hw_bridge.cpp)
  target_link_libraries(pronk-hw-bridge PRIVATE pronk_hw_bridge_node pronk::warnings)
  add_executable(test_hw_bridge_dds test/test_hw_bridge_dds.cpp)
  target_link_libraries(test_hw_bridge_dds PRIVATE pronk::testing pronk_hw_bridge_node GTest::gtest GTest::gtest_main pronk::warnings)
  target_compile_definitions(test_hw_bridge_dds PRIVATE PRONK_HW_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  if(TARGET pronk_hw_bridge_sim)
    target_compile_definitions(test_hw_bridge_dds PRIVATE PRONK_HW_HAVE_SIM=1)
  endif()
  add_test(NAME hw_bridge_dds COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:test_hw_bridge_dds>)
  set_tests_properties(hw_bridge_dds PROPERTIES TIMEOUT 120)
else()
  pronk_test_dependency_missing("hw_bridge: pronk::services missing (hw_bridge_dds)")
endif()
