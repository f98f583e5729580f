# tools/cli: the `pronk` dispatcher, launch, topic (foundation)
# tools/bag: record / replay / bag info; tools/dashboard: Python dashboards and binding
foreach(sub cli bag dashboard)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
