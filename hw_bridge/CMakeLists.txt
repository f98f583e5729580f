# Hardware bridge: MIT-protocol CAN actuators over SocketCAN, with an
# in-process virtual bus and actuator emulator for tests.

# pronk::can: codec, pure functions.
add_library(pronk_can src/can_codec.cpp)
add_library(pronk::can ALIAS pronk_can)
target_include_directories(pronk_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pronk_can PRIVATE pronk::warnings)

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
target_link_libraries(pronk_hw_bridge PUBLIC pronk::can pronk::common Threads::Threads PRIVATE pronk::warnings)

add_executable(pronk-can-emulator src/emulator_main.cpp)
target_link_libraries(pronk-can-emulator PRIVATE pronk::hw_bridge pronk::warnings)

# SocketCAN end-to-end check run inside the QEMU VM (hw_bridge/vmtest).
add_executable(pronk-hw-vmcheck src/vmcheck_main.cpp)
target_link_libraries(pronk-hw-vmcheck PRIVATE pronk::hw_bridge pronk::warnings)

add_executable(bench_hw_bridge src/bench_main.cpp)
target_link_libraries(bench_hw_bridge PRIVATE pronk::hw_bridge pronk::warnings)

pronk_add_gtest(test_hw_codec SOURCES test/test_codec.cpp LIBS pronk::can TIMEOUT 120)
pronk_add_gtest(test_hw_bridge
  SOURCES test/test_virtual_bus.cpp test/test_emulator.cpp test/test_bridge.cpp test/test_calibration.cpp
  LIBS pronk::hw_bridge TIMEOUT 300)
target_compile_definitions(test_hw_bridge PRIVATE PRONK_HW_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

# Real SocketCAN inside a QEMU (TCG) VM booting the Debian kernel.
add_test(NAME hw_bridge_vmtest
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vmtest/run_vmtest.sh
          $<TARGET_FILE:pronk-can-emulator> $<TARGET_FILE:pronk-hw-vmcheck>
          ${CMAKE_CURRENT_SOURCE_DIR}/config/vcan_4bus.yaml)
set_tests_properties(hw_bridge_vmtest PROPERTIES TIMEOUT 240 LABELS "slow;vm")
