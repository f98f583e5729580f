# pronk-learner: episodic fILC over the sim's episode service and continuous fILC over the
# streaming topics (docs/learner.md, "DDS process").
if(TARGET pronk::learner_sim)
  add_executable(pronk-learner pronk_learner.cpp learner_args.cpp learner_node.cpp
                               learner_node_continuous.cpp dds_episodic_plant.cpp dds_continuous_plant.cpp)
  target_link_libraries(pronk-learner PRIVATE pronk::learner_sim pronk::services nlohmann_json::nlohmann_json
                                              pronk::warnings)
  add_test(NAME pronk_learner_rejects_unknown_arg
           COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:pronk-learner> --bogus)
  add_test(NAME pronk_learner_rejects_continuous_without_h
           COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:pronk-learner> --out x --continuous)
  add_test(NAME pronk_learner_rejects_bad_settle
           COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:pronk-learner> --out x --continuous
                   --h-in H.json --settle-s nan)
  add_test(NAME pronk_learner_rejects_bad_iterations
           COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:pronk-learner> --out x --iterations -1)
  add_test(NAME pronk_learner_rejects_bad_in_flight
           COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:pronk-learner> --out x --in-flight 0)
  add_test(NAME pronk_learner_rejects_auto_with_names
           COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:pronk-learner> --out x
                   --workers auto,/pronk/sim/episode)
  # Opens a DDS participant before reading the plan: own network namespace.
  add_test(NAME pronk_learner_rejects_missing_plan
           COMMAND ${PRONK_NETNS_WRAPPER} sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:pronk-learner>
                   --plan /nonexistent/plan.json --out ${CMAKE_CURRENT_BINARY_DIR}/rejects_out)
else()
  pronk_test_dependency_missing("learner/node: pronk::learner_sim missing (pronk-learner tests)")
endif()

# DdsContinuousPlant against a synthetic stream with known apexes (DDS: own network namespace).
if(TARGET pronk::learner_sim AND TARGET GTest::gtest_main)
  add_executable(test_dds_continuous_plant ../test/test_dds_continuous_plant.cpp dds_continuous_plant.cpp)
  target_link_libraries(test_dds_continuous_plant PRIVATE pronk::learner pronk::services GTest::gtest
                                                          GTest::gtest_main pronk::warnings)
  add_test(NAME test_dds_continuous_plant
           COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:test_dds_continuous_plant>)
  set_tests_properties(test_dds_continuous_plant PROPERTIES TIMEOUT 60)
endif()

# DdsEpisodicPlant on two real episode workers: batch = single runs, a single run survives a
# killed worker (DDS: own network namespace).
if(TARGET pronk::learner_sim AND TARGET GTest::gtest_main AND TARGET pronk-sim-node)
  add_executable(test_dds_episodic_plant ../test/test_dds_episodic_plant.cpp dds_episodic_plant.cpp)
  target_link_libraries(test_dds_episodic_plant PRIVATE pronk::learner_sim pronk::services pronk::testing
                                                        GTest::gtest GTest::gtest_main pronk::warnings)
  target_compile_definitions(test_dds_episodic_plant PRIVATE PRONK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                             PRONK_SIM_NODE="$<TARGET_FILE:pronk-sim-node>")
  add_dependencies(test_dds_episodic_plant pronk-sim-node)
  add_test(NAME test_dds_episodic_plant
           COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:test_dds_episodic_plant>)
  set_tests_properties(test_dds_episodic_plant PROPERTIES TIMEOUT 300)
endif()
