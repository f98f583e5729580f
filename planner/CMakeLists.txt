find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(pronk_planner
  src/config.cpp
  src/contact.cpp
  src/energy_audit.cpp
  src/losses.cpp
  src/nlp.cpp
  src/planner.cpp
  src/sweep.cpp)
add_library(pronk::planner ALIAS pronk_planner)
target_include_directories(pronk_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pronk_planner
  PUBLIC pronk::common Eigen3::Eigen
  PRIVATE PkgConfig::IPOPT pronk::warnings)

add_executable(pronk-plan app/pronk_plan.cpp)
target_link_libraries(pronk-plan PRIVATE pronk::planner pronk::warnings)

pronk_add_gtest(test_planner_model
  SOURCES test/test_model.cpp
  LIBS pronk::planner
  TIMEOUT 60)

pronk_add_gtest(test_planner_derivatives
  SOURCES test/test_nlp_derivatives.cpp
  LIBS pronk::planner
  TIMEOUT 120)

pronk_add_gtest(test_planner_options
  SOURCES test/test_losses.cpp test/test_contact.cpp
  LIBS pronk::planner
  TIMEOUT 300)
target_compile_definitions(test_planner_options PRIVATE
  PRONK_PLANNER_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

pronk_add_gtest(test_planner_solve
  SOURCES test/test_solve.cpp
  LIBS pronk::planner
  TIMEOUT 300)
target_compile_definitions(test_planner_solve PRIVATE
  PRONK_PLANNER_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

pronk_add_gtest(test_planner_sweep
  SOURCES test/test_sweep.cpp
  LIBS pronk::planner
  TIMEOUT 900)
target_compile_definitions(test_planner_sweep PRIVATE
  PRONK_PLANNER_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

add_test(NAME planner_cli_bad_input
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/test_cli.sh $<TARGET_FILE:pronk-plan>
          ${CMAKE_CURRENT_SOURCE_DIR}/config)
set_tests_properties(planner_cli_bad_input PROPERTIES TIMEOUT 120)

add_test(NAME planner_cli_sweep
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/test_cli_sweep.sh $<TARGET_FILE:pronk-plan>
          ${CMAKE_CURRENT_SOURCE_DIR}/config)
set_tests_properties(planner_cli_sweep PROPERTIES TIMEOUT 600)

add_executable(bench_planner bench/bench_planner.cpp)
target_compile_definitions(bench_planner PRIVATE
  PRONK_PLANNER_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
target_link_libraries(bench_planner PRIVATE pronk::planner pronk::warnings)
add_subdirectory(node)
