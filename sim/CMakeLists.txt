# pronk::sim — full-order plant (Simbody model + SUNDIALS CVODE), CLI, bench, tests.
find_package(Simbody REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

add_library(pronk_sim
  src/config.cpp
  src/energy_audit.cpp
  src/fixed_step.cpp
  src/model.cpp
  src/simulator.cpp
  src/episode_runner.cpp
  src/eigen_lu_solver.cpp
  src/terrain.cpp
  src/tree_dynamics.cpp
  src/tree_dynamics_reference.cpp)
add_library(pronk::sim ALIAS pronk_sim)
target_include_directories(pronk_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${Simbody_INCLUDE_DIR})
# Simbody's libSimTKmath exports SUNDIALS-2.3 N_V*/dense* symbols that clash with
# SUNDIALS 6 (docs/sim.md): link the static SUNDIALS archives first, hide their
# symbols, then SimTK.
target_link_libraries(pronk_sim
  PUBLIC pronk::common
  PRIVATE SUNDIALS::cvode_static SUNDIALS::nvecserial_static SUNDIALS::sunmatrixdense_static
          SUNDIALS::sunlinsoldense_static
          ${Simbody_LIBRARIES} PkgConfig::URDFDOM Eigen3::Eigen pronk::warnings)
target_link_options(pronk_sim INTERFACE "LINKER:--exclude-libs,ALL")
# Debian builds Simbody without NDEBUG and some SimTK class layouts depend on it:
# compile the Simbody translation units without NDEBUG or State accessors crash.
target_compile_options(pronk_sim PRIVATE -UNDEBUG -Wno-deprecated-declarations -Wno-pedantic
  -Wno-array-bounds)   # GCC 12 false positive on SimTK::Mat33::diag() (stride-4 Vec view)

add_executable(pronk-sim app/pronk_sim.cpp)
target_link_libraries(pronk-sim PRIVATE pronk::sim pronk::warnings)

add_executable(bench_sim bench/bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE pronk::sim pronk::warnings)
target_compile_definitions(bench_sim PRIVATE PRONK_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(sim_convergence bench/sim_convergence.cpp)
target_link_libraries(sim_convergence PRIVATE pronk::sim pronk::warnings)
target_compile_definitions(sim_convergence PRIVATE PRONK_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

pronk_add_gtest(test_sim
  SOURCES test/test_sim_model.cpp test/test_sim_physics.cpp test/test_sim_api.cpp
          test/test_sim_kinematics.cpp test/test_sim_tree.cpp test/test_sim_com.cpp
          test/test_sim_smoothness.cpp test/test_sim_energy.cpp
  LIBS pronk::sim
  TIMEOUT 300)
# test_sim_kinematics.cpp checks internals (src/model.hpp) and includes Simbody:
# compile it like the library sources (-UNDEBUG, see above).
target_include_directories(test_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${Simbody_INCLUDE_DIR})
target_link_libraries(test_sim PRIVATE Eigen3::Eigen)
set_source_files_properties(test/test_sim_kinematics.cpp test/test_sim_tree.cpp PROPERTIES COMPILE_OPTIONS
  "-UNDEBUG;-Wno-deprecated-declarations;-Wno-pedantic;-Wno-array-bounds")
target_compile_definitions(test_sim PRIVATE PRONK_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  PRONK_SIM_CLI="$<TARGET_FILE:pronk-sim>")
add_dependencies(test_sim pronk-sim)
# Statics (spring and contact sizes) through the public API only.
pronk_add_gtest(test_sim_statics SOURCES test/test_sim_statics.cpp LIBS pronk::sim TIMEOUT 120)
target_compile_definitions(test_sim_statics PRIVATE PRONK_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# Phase 2: DDS process (needs the runtime and the generated messages).
option(PRONK_SIM_BUILD_NODE "Build pronk-sim-node (DDS)" ON)
if(PRONK_SIM_BUILD_NODE AND TARGET pronk::services AND TARGET pronk::msgs)
  # The realtime plant's lifecycle node, also used by the cross-plant contract test.
  add_library(pronk_sim_node STATIC node/sim_plant_node.cpp)
  add_library(pronk::sim_node ALIAS pronk_sim_node)
  target_include_directories(pronk_sim_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
  target_link_libraries(pronk_sim_node PUBLIC pronk::sim pronk::services pronk::msgs PRIVATE pronk::services_ros_topics pronk::warnings)
  add_executable(pronk-sim-node node/pronk_sim_node.cpp)
  target_link_libraries(pronk-sim-node PRIVATE pronk::sim_node pronk::warnings)
  add_executable(test_sim_node test/test_sim_node.cpp)
  target_link_libraries(test_sim_node PRIVATE pronk::testing pronk::services pronk::msgs GTest::gtest GTest::gtest_main pronk::warnings)
  target_compile_definitions(test_sim_node PRIVATE PRONK_SIM_NODE="$<TARGET_FILE:pronk-sim-node>")
  add_dependencies(test_sim_node pronk-sim-node)
  add_test(NAME test_sim_node COMMAND ${PRONK_NETNS_WRAPPER} $<TARGET_FILE:test_sim_node>)
  set_tests_properties(test_sim_node PROPERTIES TIMEOUT 180)
else()
  pronk_test_dependency_missing("sim: pronk-sim-node off or pronk::services/pronk::msgs missing (test_sim_node)")
endif()

# Peer benchmark against MuJoCo (optional: Debian libmujoco-dev; docs/sim.md). Found by
# header + library: Debian's mujocoConfig.cmake names a missing qhull include directory.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  add_executable(bench_sim_mujoco bench/bench_sim_mujoco.cpp)
  target_include_directories(bench_sim_mujoco PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(bench_sim_mujoco PRIVATE pronk::sim ${MUJOCO_LIBRARY} pronk::warnings)
  target_compile_definitions(bench_sim_mujoco PRIVATE PRONK_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
else()
  message(STATUS "MuJoCo not found: bench_sim_mujoco not built (optional, libmujoco-dev)")
endif()
