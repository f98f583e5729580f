# End-to-end: reference source (pronk-planner, else --plan), two pronk-sim-node episode workers and
# pronk-learner as separate processes over DDS in one network namespace (docs/learner.md).
if(TARGET pronk::services AND TARGET pronk-learner AND TARGET pronk-sim-node)
  add_executable(e2e_episodic e2e_episodic.cpp)
  target_link_libraries(e2e_episodic PRIVATE pronk::testing pronk::services pronk::msgs nlohmann_json::nlohmann_json pronk::warnings)
  add_dependencies(e2e_episodic pronk-learner pronk-sim-node)
  # Without these the test silently narrows (no in-process comparison, --plan instead of the node).
  if(TARGET pronk-learn)
    add_dependencies(e2e_episodic pronk-learn)
  else()
    pronk_test_dependency_missing("tests/e2e: pronk-learn missing (e2e_episodic_learning's in-process comparison)")
  endif()
  if(TARGET pronk-planner)
    add_dependencies(e2e_episodic pronk-planner)
  else()
    pronk_test_dependency_missing("tests/e2e: pronk-planner missing (e2e_episodic_learning's planner reference)")
  endif()
  add_test(NAME e2e_episodic_learning
           COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:e2e_episodic>
                   --bin $<TARGET_FILE_DIR:pronk-learner>
                   --plan ${CMAKE_SOURCE_DIR}/planner/examples/elastic_plan.json
                   --out ${CMAKE_CURRENT_BINARY_DIR}/e2e_episodic_out
                   --config ${CMAKE_CURRENT_SOURCE_DIR}/episodic_replace_nominal.yaml
                   --iterations 10 --factor 0.4 --timeout-s 85)
  set_tests_properties(e2e_episodic_learning PROPERTIES TIMEOUT 120)
  # Worker loss (issue #21): kill -9 of one of two workers mid-identification, detected within
  # 2 s, episode re-dispatched, worker restarted and rejoining, result bit-identical.
  add_executable(e2e_worker_loss e2e_worker_loss.cpp)
  target_link_libraries(e2e_worker_loss PRIVATE pronk::testing pronk::services pronk::msgs nlohmann_json::nlohmann_json pronk::warnings)
  add_dependencies(e2e_worker_loss pronk-learner pronk-sim-node)
  add_test(NAME e2e_worker_loss
           COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:e2e_worker_loss>
                   --bin $<TARGET_FILE_DIR:pronk-learner>
                   --plan ${CMAKE_SOURCE_DIR}/planner/examples/elastic_plan.json
                   --config ${CMAKE_CURRENT_SOURCE_DIR}/episodic_replace_nominal.yaml
                   --sim-config ${CMAKE_SOURCE_DIR}/sim/config/precise.yaml
                   --out ${CMAKE_CURRENT_BINARY_DIR}/e2e_worker_loss_out
                   --iterations 500)
  set_tests_properties(e2e_worker_loss PROPERTIES TIMEOUT 400)
else()
  pronk_test_dependency_missing("tests/e2e: pronk::services, pronk-learner or pronk-sim-node missing (e2e_episodic_learning)")
endif()

# Swap test (issue #6): continuous learning through the streaming topics with the committed
# launch files learner/launch/continuous_{sim,hw}.yaml, once against pronk-sim-node realtime and
# once against pronk-hw-bridge --backend sim (docs/learner.md, "DDS process").
if(TARGET pronk::services AND TARGET pronk-learner AND TARGET pronk-sim-node AND TARGET pronk-hw-bridge
   AND TARGET pronk-learn AND TARGET pronk_launch)
  add_executable(e2e_swap e2e_swap.cpp)
  target_link_libraries(e2e_swap PRIVATE pronk::testing pronk::services pronk::msgs nlohmann_json::nlohmann_json pronk::warnings)
  add_dependencies(e2e_swap pronk-learner pronk-sim-node pronk-hw-bridge pronk-learn pronk_launch)
  add_test(NAME e2e_continuous_swap
           COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:e2e_swap>
                   --bin $<TARGET_FILE_DIR:pronk-learner> --src ${CMAKE_SOURCE_DIR}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/e2e_swap_work --strides 24)
  set_tests_properties(e2e_continuous_swap PROPERTIES TIMEOUT 240)
else()
  pronk_test_dependency_missing("tests/e2e: learner, sim node, hw bridge, pronk-learn or pronk-launch missing (e2e_continuous_swap)")
endif()

# FeedforwardProfile time origins (TIME_ORIGIN_STAMP in the past / future) on both streaming plants.
if(TARGET pronk::services AND TARGET pronk-sim-node AND TARGET pronk-hw-bridge)
  add_executable(e2e_time_origin e2e_time_origin.cpp)
  target_link_libraries(e2e_time_origin PRIVATE pronk::testing pronk::services pronk::msgs pronk::warnings)
  add_dependencies(e2e_time_origin pronk-sim-node pronk-hw-bridge)
  add_test(NAME e2e_feedforward_time_origin
           COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:e2e_time_origin>
                   --bin $<TARGET_FILE_DIR:pronk-sim-node> --src ${CMAKE_SOURCE_DIR}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/e2e_time_origin_work)
  set_tests_properties(e2e_feedforward_time_origin PROPERTIES TIMEOUT 120)
else()
  pronk_test_dependency_missing("tests/e2e: pronk::services, pronk-sim-node or pronk-hw-bridge missing (e2e_feedforward_time_origin)")
endif()
