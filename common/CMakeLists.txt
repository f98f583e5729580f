add_library(pronk_common
  src/cli.cpp
  src/archive.cpp
  src/config.cpp
  src/data_dir.cpp
  src/feedforward.cpp
  src/plan.cpp
  src/plant.cpp)
add_library(pronk::common ALIAS pronk_common)
target_include_directories(pronk_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Build-tree fallback of pronk::dataRoot() (installed programs look next to themselves first).
set_source_files_properties(src/data_dir.cpp PROPERTIES
  COMPILE_DEFINITIONS PRONK_SOURCE_ROOT="${CMAKE_SOURCE_DIR}")
target_link_libraries(pronk_common PUBLIC yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE pronk::warnings)

pronk_add_gtest(test_common
  SOURCES test/test_cli.cpp test/test_config.cpp test/test_archive.cpp test/test_feedforward.cpp test/test_robot_layout.cpp test/test_plan.cpp test/test_plant.cpp test/test_progress.cpp
  LIBS pronk::common pronk::testing)

# Header-only helpers shared by tests of every component.
add_library(pronk_testing INTERFACE)
add_library(pronk::testing ALIAS pronk_testing)
target_include_directories(pronk_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
