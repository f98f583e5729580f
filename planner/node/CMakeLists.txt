# pronk-planner: the planner as a DDS service (/pronk/plan, latched /pronk/reference).
# Needs the node runtime (services/); skipped when that component is not configured.
if(NOT TARGET pronk::services)
  pronk_test_dependency_missing("planner/node: pronk::services missing (pronk-planner, planner_node_dds)")
  return()
endif()

# The node (service, worker process, override keys) as a library; main() parses flags and runs it.
add_library(pronk_planner_node STATIC planner_service.cpp solver_worker.cpp plan_overrides.cpp)
target_include_directories(pronk_planner_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pronk_planner_node PUBLIC pronk::planner pronk::services pronk::msgs
                      PRIVATE pronk::warnings)
add_executable(pronk-planner pronk_planner.cpp)
target_link_libraries(pronk-planner PRIVATE pronk_planner_node pronk::warnings)

add_executable(test_planner_node ../test/test_planner_node.cpp)
target_link_libraries(test_planner_node PRIVATE
  pronk::services pronk::msgs pronk::testing GTest::gtest GTest::gtest_main pronk::warnings)
target_compile_definitions(test_planner_node PRIVATE
  PRONK_PLANNER_NODE="$<TARGET_FILE:pronk-planner>"
  PRONK_PLANNER_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../config")
add_dependencies(test_planner_node pronk-planner)
add_test(NAME planner_node_dds COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:test_planner_node>)
set_tests_properties(planner_node_dds PROPERTIES TIMEOUT 240)
