# End-to-end: reference source (pronk-planner, else --plan), two pronk-sim-node episode workers and
# pronk-learner as separate processes over DDS in one network namespace (docs/learner.md).
if(TARGET pronk::runtime AND TARGET pronk-learner AND TARGET pronk-sim-node)
  add_executable(e2e_episodic e2e_episodic.cpp)
  target_link_libraries(e2e_episodic PRIVATE pronk::runtime pronk::msgs nlohmann_json::nlohmann_json pronk::warnings)
  add_dependencies(e2e_episodic pronk-learner pronk-sim-node)
  if(TARGET pronk-learn)
    add_dependencies(e2e_episodic pronk-learn)
  endif()
  if(TARGET pronk-planner)
    add_dependencies(e2e_episodic pronk-planner)
  endif()
  add_test(NAME e2e_episodic_learning
           COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:e2e_episodic>
                   --bin $<TARGET_FILE_DIR:pronk-learner>
                   --plan ${CMAKE_SOURCE_DIR}/planner/examples/elastic_plan.json
                   --out ${CMAKE_CURRENT_BINARY_DIR}/e2e_episodic_out
                   --config ${CMAKE_CURRENT_SOURCE_DIR}/episodic_replace_nominal.yaml
                   --iterations 10 --factor 0.4 --timeout-s 85)
  set_tests_properties(e2e_episodic_learning PROPERTIES TIMEOUT 120)
endif()
