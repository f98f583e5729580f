pronk_add_gtest(pronk_bag_test
  SOURCES bag_test.cpp
  LIBS pronk::bag pronk::testing SQLite::SQLite3 yaml-cpp
  TIMEOUT 60)
target_compile_definitions(pronk_bag_test PRIVATE PRONK_BAG_EXE="$<TARGET_FILE:pronk-bag>")
add_dependencies(pronk_bag_test pronk-bag)

# Live DDS record/replay test: one process tree in its own network namespace.
if(TARGET pronk-record AND TARGET pronk-replay)
  add_executable(pronk_bag_dds_test dds_record_replay_test.cpp)
  target_link_libraries(pronk_bag_dds_test PRIVATE pronk::testing pronk::bag_runtime GTest::gtest Threads::Threads
                        pronk::warnings)
  target_compile_definitions(pronk_bag_dds_test PRIVATE
    PRONK_RECORD_EXE="$<TARGET_FILE:pronk-record>" PRONK_REPLAY_EXE="$<TARGET_FILE:pronk-replay>")
  add_dependencies(pronk_bag_dds_test pronk-record pronk-replay)
  add_test(NAME pronk_bag_dds_test COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:pronk_bag_dds_test>)
  set_tests_properties(pronk_bag_dds_test PROPERTIES TIMEOUT 90)
else()
  pronk_test_dependency_missing("tools/bag: pronk-record/pronk-replay missing (pronk_bag_dds_test)")
endif()

# Interop with pronk::services nodes and the generated types (needs services + idl).
if(TARGET pronk-record AND TARGET pronk::services)
  add_executable(pronk_bag_runtime_interop_test runtime_interop_test.cpp)
  target_link_libraries(pronk_bag_runtime_interop_test PRIVATE pronk::testing pronk::bag pronk::services GTest::gtest
                        GTest::gtest_main pronk::warnings)
  target_compile_definitions(pronk_bag_runtime_interop_test PRIVATE
    PRONK_RECORD_EXE="$<TARGET_FILE:pronk-record>" PRONK_REPLAY_EXE="$<TARGET_FILE:pronk-replay>")
  add_dependencies(pronk_bag_runtime_interop_test pronk-record pronk-replay)
  add_test(NAME pronk_bag_runtime_interop_test
           COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:pronk_bag_runtime_interop_test>)
  set_tests_properties(pronk_bag_runtime_interop_test PROPERTIES TIMEOUT 60)
else()
  pronk_test_dependency_missing("tools/bag: pronk-record/pronk::services missing (pronk_bag_runtime_interop_test)")
endif()

# QoS / name conversions between the runtime and the bag (no DDS traffic).
if(TARGET pronk::bag_runtime)
  pronk_add_gtest(pronk_bag_runtime_bridge_test
    SOURCES runtime_bridge_test.cpp
    LIBS pronk::bag_runtime
    TIMEOUT 30)
else()
  pronk_test_dependency_missing("tools/bag: pronk::bag_runtime missing (pronk_bag_runtime_bridge_test)")
endif()
