# tools/cli: the `pronk` dispatcher, launch (ROS 2 YAML launch format), topic, lifecycle, estop,
# service, node (operator tools)
# tools/bag: record / replay / bag info; tools/dashboard: Python dashboards and binding
# tools/foxglove: `pronk foxglove`, Foxglove WebSocket server
foreach(sub cli bag dashboard foxglove)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
