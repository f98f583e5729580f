# `cmake --install build --prefix P` (docs/tools.md, "Install"):
#   P/bin/pronk, pronk-*            every pronk program (and the pronk-dashboard launcher)
#   P/lib/libpronk_*.a, pronk_py    the libraries (static) and the Python binding
#   P/include/pronk/...             public headers, the generated message headers
#   P/share/pronk/...               data laid out as in the source tree: sim/models, */config,
#                                   planner/examples, plot scripts, launch files, DDS/security
#                                   profiles, the Foxglove layout, idl/<pkg> interface packages
#   P/lib/pronk/pronk-* -> ../../bin, share/ament_index/.../packages/pronk
#                                   so `ros2 launch` finds `pkg: pronk` nodes when P is on
#                                   AMENT_PREFIX_PATH
# Installed programs find share/pronk relative to themselves (common/include/pronk/common/data_dir.hpp).

# Every target defined under `dir`, recursively.
function(pronk_collect_targets dir out)
  get_property(ts DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(s IN LISTS subs)
    pronk_collect_targets(${s} sub)
    list(APPEND ts ${sub})
  endforeach()
  set(${out} ${ts} PARENT_SCOPE)
endfunction()

pronk_collect_targets(${CMAKE_SOURCE_DIR} _pronk_targets)
set(_pronk_exes)
set(_pronk_exe_names)
set(_pronk_libs)
foreach(t IN LISTS _pronk_targets)
  get_target_property(type ${t} TYPE)
  if(type STREQUAL "EXECUTABLE")
    get_target_property(name ${t} OUTPUT_NAME)
    if(NOT name)
      set(name ${t})
    endif()
    # Programs only: no tests, test helpers or benchmarks.
    if(name MATCHES "^pronk" AND NOT name MATCHES "test")
      list(APPEND _pronk_exes ${t})
      list(APPEND _pronk_exe_names ${name})
    endif()
  elseif(type STREQUAL "STATIC_LIBRARY" AND t MATCHES "^pronk" AND NOT t MATCHES "test")
    list(APPEND _pronk_libs ${t})
  elseif(type STREQUAL "MODULE_LIBRARY" AND t STREQUAL "pronk_py")
    install(TARGETS pronk_py LIBRARY DESTINATION lib)
  endif()
endforeach()
install(TARGETS ${_pronk_exes} RUNTIME DESTINATION bin)
install(TARGETS ${_pronk_libs} ARCHIVE DESTINATION lib)

# The dashboard launcher finds ../share/pronk/pronk_dashboard.py and ../lib/pronk_py itself.
if(TARGET pronk_py)
  install(PROGRAMS ${CMAKE_BINARY_DIR}/bin/pronk-dashboard DESTINATION bin)
  install(FILES ${CMAKE_SOURCE_DIR}/tools/dashboard/pronk_dashboard.py DESTINATION share/pronk)
  list(APPEND _pronk_exe_names pronk-dashboard)
endif()

# Headers: every component's include/ and the generated messages.
file(GLOB _pronk_include_dirs LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/*/include
     ${CMAKE_SOURCE_DIR}/tools/*/include)
foreach(d IN LISTS _pronk_include_dirs)
  install(DIRECTORY ${d}/ DESTINATION include)
endforeach()
if(TARGET pronk_msgs_cpp)
  install(DIRECTORY ${CMAKE_BINARY_DIR}/idl/generated/cpp/ DESTINATION include
          FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
endif()

# Data, at the same relative paths as in the source tree.
set(_pronk_share share/pronk)
foreach(d sim/models sim/config planner/config planner/examples planner/scripts learner/config
          learner/scripts learner/launch hw_bridge/config config scripts/launch)
  if(IS_DIRECTORY ${CMAKE_SOURCE_DIR}/${d})
    get_filename_component(parent ${d} DIRECTORY)
    install(DIRECTORY ${CMAKE_SOURCE_DIR}/${d} DESTINATION ${_pronk_share}/${parent}
            PATTERN "__pycache__" EXCLUDE)
  endif()
endforeach()
install(FILES ${CMAKE_SOURCE_DIR}/sim/scripts/plot_sim.py DESTINATION ${_pronk_share}/sim/scripts)
install(FILES ${CMAKE_SOURCE_DIR}/tools/foxglove/pronk_layout.json
        DESTINATION ${_pronk_share}/tools/foxglove)
# Interface packages (each with package.xml): colcon-buildable copies for ROS 2 users.
file(GLOB _pronk_idl_pkgs LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/idl/*)
foreach(p IN LISTS _pronk_idl_pkgs)
  if(EXISTS ${p}/package.xml)
    install(DIRECTORY ${p} DESTINATION ${_pronk_share}/idl)
  endif()
endforeach()

# ros2 launch: `pkg: pronk` + `exec: pronk-sim-node` -> P/lib/pronk/pronk-sim-node.
install(CODE "
  set(_dst \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}\")
  file(MAKE_DIRECTORY \"\${_dst}/lib/pronk\" \"\${_dst}/share/ament_index/resource_index/packages\")
  file(TOUCH \"\${_dst}/share/ament_index/resource_index/packages/pronk\")
  foreach(n ${_pronk_exe_names})
    file(CREATE_LINK \"../../bin/\${n}\" \"\${_dst}/lib/pronk/\${n}\" SYMBOLIC)
  endforeach()
")
