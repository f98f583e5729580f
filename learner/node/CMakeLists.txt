# pronk-learner: episodic fILC over DDS (docs/learner.md, "DDS process").
if(TARGET pronk::ilc_sim)
  add_executable(pronk-learner pronk_learner.cpp)
  target_link_libraries(pronk-learner PRIVATE pronk::ilc_sim pronk::runtime nlohmann_json::nlohmann_json
                                              pronk::warnings)
  target_compile_definitions(pronk-learner PRIVATE
    PRONK_LEARNER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/.."
    PRONK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME pronk_learner_rejects_unknown_arg
           COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:pronk-learner> --bogus)
  add_test(NAME pronk_learner_rejects_bad_iterations
           COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:pronk-learner> --out x --iterations -1)
  # Opens a DDS participant before reading the plan: own network namespace.
  add_test(NAME pronk_learner_rejects_missing_plan
           COMMAND ${PRONK_NETNS_WRAPPER} sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:pronk-learner>
                   --plan /nonexistent/plan.json --out ${CMAKE_CURRENT_BINARY_DIR}/rejects_out)
endif()
