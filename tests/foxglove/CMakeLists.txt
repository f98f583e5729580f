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

# The shipped layout (tools/foxglove/pronk_layout.json) only refers to fields that exist.
add_test(NAME foxglove_layout_check
  COMMAND ${PRONK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/layout_check.js ${CMAKE_SOURCE_DIR})
set_tests_properties(foxglove_layout_check PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED foxglove_npm)

# --sim-time and --client-publish against the sim at half real time (it publishes /clock then):
# Time frames and message stamps in sim time; a passive JointCommand published by the client
# reaches the sim, non-finite ones are rejected by the sim itself (its log counts them).
add_test(NAME foxglove_sim_time_client_publish
  COMMAND ${PRONK_NETNS_WRAPPER} env SIM_ARGS=--rtf\ 0.5 ${CMAKE_CURRENT_SOURCE_DIR}/run_live.sh
          $<TARGET_FILE_DIR:pronk-foxglove> publish --sim-time --client-publish)
set_tests_properties(foxglove_sim_time_client_publish PROPERTIES
  TIMEOUT 120 FIXTURES_REQUIRED foxglove_npm RUN_SERIAL TRUE)

# Bad arguments: exit code 2 and a message naming the option.
foreach(case "topics;(;invalid regular expression" "port;70000;--port" "address;10.1.2.3;cannot listen on 10.1.2.3"
        "address;not-an-ip;address: not an IP address")
  list(GET case 0 opt)
  list(GET case 1 val)
  list(GET case 2 msg)
  string(MAKE_C_IDENTIFIER "${opt}_${val}" id)
  add_test(NAME foxglove_bad_${id}
    COMMAND ${PRONK_NETNS_WRAPPER} sh -c "out=$(\"$0\" --$1 \"$2\" 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q -- \"$3\""
            $<TARGET_FILE:pronk-foxglove> ${opt} ${val} ${msg})
  set_tests_properties(foxglove_bad_${id} PROPERTIES TIMEOUT 30)
endforeach()

# `pronk foxglove` through the dispatcher: listed by `pronk --help`, its own help exits 0.
add_test(NAME foxglove_cli_help
  COMMAND sh -c "\"$0\" --help | grep -qx '  foxglove' && \"$0\" foxglove --help | grep -q 'ws://localhost'"
          $<TARGET_FILE:pronk_cli>)
set_tests_properties(foxglove_cli_help PROPERTIES TIMEOUT 30)
