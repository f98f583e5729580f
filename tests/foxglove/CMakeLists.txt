# `pronk foxglove` end to end (netns, loopback): a Node.js client built on the npm packages
# @foxglove/ws-protocol, @foxglove/rosmsg and @foxglove/rosmsg2-serialization (package-lock.json;
# npm_setup.sh installs them into node_modules here) against pronk-sim-node realtime at 500 Hz.
if(NOT TARGET pronk-foxglove OR NOT TARGET pronk-sim-node OR NOT TARGET pronk_cli)
  return()
endif()
find_program(PRONK_NODE node)
if(NOT PRONK_NODE)
  message(WARNING "tests/foxglove: node not found (scripts/install_deps.sh installs nodejs); tests disabled")
  return()
endif()

# Installs the npm packages once (no-op when node_modules is up to date with the lock file).
add_test(NAME foxglove_npm_setup COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/npm_setup.sh)
set_tests_properties(foxglove_npm_setup PROPERTIES TIMEOUT 300 FIXTURES_SETUP foxglove_npm)

# Channels, schemas, decoded values, rates (>= 90 % of what the sim published), unsubscribe.
add_test(NAME foxglove_live_sim
  COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/run_live.sh
          $<TARGET_FILE_DIR:pronk-foxglove> live)
# One client stops reading: its drops are counted and reported, the other client and the sim
# keep their rate. Small buffers (64 KiB, 100 messages) so the stall fills them within seconds.
add_test(NAME foxglove_slow_client
  COMMAND ${PRONK_NETNS_WRAPPER} ${CMAKE_CURRENT_SOURCE_DIR}/run_live.sh
          $<TARGET_FILE_DIR:pronk-foxglove> slow --queue-size 100 --send-buffer-kib 64)
set_tests_properties(foxglove_live_sim foxglove_slow_client PROPERTIES
  TIMEOUT 120 FIXTURES_REQUIRED foxglove_npm RUN_SERIAL TRUE)
