# pronk::learner: functional iterative learning control (docs/learner.md).
# The core library has no plant and no DDS; the sim adapter, the CLI and the
# benchmark are built when the sim component is part of the build.

add_library(pronk_learner
  src/config.cpp
  src/continuous_limits.cpp
  src/filc.cpp
  src/input_cost.cpp
  src/learning.cpp
  src/plant.cpp
  src/metered_plant.cpp
  src/run_output.cpp)
add_library(pronk::learner ALIAS pronk_learner)
target_include_directories(pronk_learner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pronk_learner PUBLIC pronk::common Eigen3::Eigen Threads::Threads
                                PRIVATE nlohmann_json::nlohmann_json pronk::warnings)

pronk_add_gtest(test_learner
  SOURCES test/test_basis.cpp test/test_gain.cpp test/test_linear_filc.cpp test/test_files.cpp test/test_config.cpp test/test_extensions.cpp test/test_metered.cpp test/test_continuous_limits.cpp test/test_run_output.cpp test/test_continuous_leak.cpp test/test_input_cost.cpp
  LIBS pronk::learner pronk::testing
  TIMEOUT 120)
target_compile_definitions(test_learner PRIVATE PRONK_LEARNER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

if(TARGET pronk::sim)
  add_library(pronk_learner_sim src/sim_plant.cpp)
  add_library(pronk::learner_sim ALIAS pronk_learner_sim)
  target_link_libraries(pronk_learner_sim PUBLIC pronk::learner pronk::sim PRIVATE pronk::warnings)

  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/pronk_learn.cpp)
    add_executable(pronk-learn app/pronk_learn.cpp app/learn_app.cpp)
    target_link_libraries(pronk-learn PRIVATE pronk::learner_sim pronk::common nlohmann_json::nlohmann_json
                                              pronk::warnings)
    # Bad input must exit with code 2 and a message.
    set(_bad_yaml ${CMAKE_CURRENT_BINARY_DIR}/bad_filc.yaml)
    file(WRITE ${_bad_yaml} "filc:\n  unknown_key: 1\n")
    foreach(_case
        "unknown_arg|--bogus"
        "missing_plan|--plan;/nonexistent/plan.json;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_out"
        "bad_iterations|--plan;x.json;--out;d;--iterations;-3"
        "bad_config|--plan;${CMAKE_CURRENT_SOURCE_DIR}/test/data/tiny_plan.json;--config;${_bad_yaml};--out;${CMAKE_CURRENT_BINARY_DIR}/cli_out"
        "bad_state_in|--continuous;--plan;${CMAKE_CURRENT_SOURCE_DIR}/test/data/tiny_plan.json;--state-in;/nonexistent/state.json;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_out"
        "state_in_episodic|--plan;${CMAKE_CURRENT_SOURCE_DIR}/test/data/tiny_plan.json;--state-in;x.json;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_out")
      string(REPLACE "|" ";" _parts "${_case}")
      list(POP_FRONT _parts _name)
      add_test(NAME pronk_learn_rejects_${_name}
               COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:pronk-learn> ${_parts})
    endforeach()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_learner.cpp)
    add_executable(bench_learner bench/bench_learner.cpp)
    target_link_libraries(bench_learner PRIVATE pronk::learner_sim pronk::testing nlohmann_json::nlohmann_json pronk::warnings)
    target_compile_definitions(bench_learner PRIVATE PRONK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    if(TARGET pronk::services)  # --h-repeat: the DDS plant in the bench process
      target_sources(bench_learner PRIVATE bench/bench_h_scaling.cpp node/dds_episodic_plant.cpp)
      target_link_libraries(bench_learner PRIVATE pronk::services)
      target_compile_definitions(bench_learner PRIVATE PRONK_BENCH_DDS=1)
    endif()
    add_executable(diag_learner bench/diag_learner.cpp)
    target_link_libraries(diag_learner PRIVATE pronk::learner_sim pronk::warnings)
    target_compile_definitions(diag_learner PRIVATE PRONK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    add_executable(diag_continuous bench/diag_continuous.cpp)
    target_link_libraries(diag_continuous PRIVATE pronk::learner_sim pronk::warnings)
    target_compile_definitions(diag_continuous PRIVATE PRONK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()

  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_sim_learning.cpp)
    pronk_add_gtest(test_learner_sim
      SOURCES test/test_sim_learning.cpp test/test_continuous_learning.cpp
      LIBS pronk::learner_sim
      TIMEOUT 240)
    target_compile_definitions(test_learner_sim PRIVATE PRONK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    # Energy audit on learned / open-loop / planned strides (issue 13, docs/energy.md).
    pronk_add_gtest(test_learner_energy
      SOURCES test/test_energy_audit.cpp
      LIBS pronk::learner_sim pronk::planner
      TIMEOUT 240)
    target_compile_definitions(test_learner_energy PRIVATE PRONK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    add_executable(energy_table bench/energy_table.cpp)
    target_link_libraries(energy_table PRIVATE pronk::learner_sim pronk::planner pronk::warnings)
    target_compile_definitions(energy_table PRIVATE PRONK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
else()
  pronk_test_dependency_missing("learner: pronk::sim missing (test_learner_sim, pronk-learn tests)")
endif()

if(TARGET pronk::services)
  add_subdirectory(node)
else()
  pronk_test_dependency_missing("learner: pronk::services missing (pronk-learner tests)")
endif()
