# tools/bag: rosbag2 (sqlite3 storage, schema 3, metadata v5) writer/reader,
# `pronk-bag info`, and the DDS record/replay nodes.
find_package(SQLite3 REQUIRED)

add_library(pronk_bag
  src/qos.cpp
  src/writer.cpp
  src/reader.cpp)
add_library(pronk::bag ALIAS pronk_bag)
target_include_directories(pronk_bag PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pronk_bag PRIVATE SQLite::SQLite3 yaml-cpp pronk::warnings)

add_executable(pronk-bag app/pronk_bag.cpp)
target_link_libraries(pronk-bag PRIVATE pronk::bag pronk::common pronk::warnings)

# DDS nodes: pronk::services's generic (serialized CDR) pub/sub and graph (services/).
if(TARGET pronk::services)
  add_library(pronk_bag_runtime src/runtime_bridge.cpp)
  add_library(pronk::bag_runtime ALIAS pronk_bag_runtime)
  target_include_directories(pronk_bag_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(pronk_bag_runtime PUBLIC pronk::bag pronk::services PRIVATE pronk::warnings)

  add_executable(pronk-record app/pronk_record.cpp)
  target_link_libraries(pronk-record PRIVATE pronk::bag_runtime Threads::Threads pronk::warnings)
  add_executable(pronk-replay app/pronk_replay.cpp)
  target_link_libraries(pronk-replay PRIVATE pronk::bag_runtime Threads::Threads pronk::warnings)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/CMakeLists.txt)
  add_subdirectory(test)
endif()

# docker/compose.yaml validates without a Docker engine (Debian docker-compose 1.29).
find_program(PRONK_DOCKER_COMPOSE docker-compose)
if(PRONK_DOCKER_COMPOSE)
  add_test(NAME pronk_compose_config COMMAND ${CMAKE_SOURCE_DIR}/docker/check_compose.sh)
  set_tests_properties(pronk_compose_config PROPERTIES TIMEOUT 60)
else()
  pronk_test_dependency_missing("tools/bag: docker-compose not found (pronk_compose_config)")
endif()

# Throughput benchmark (not a test): build/bin/pronk_bag_bench [N] [BYTES]
add_executable(pronk_bag_bench bench/bag_bench.cpp)
target_link_libraries(pronk_bag_bench PRIVATE pronk::bag pronk::common pronk::warnings)

# Recorder throughput over DDS (not a test):
# tests/netns_run.sh build/bin/pronk_record_bench build/bin/pronk-record [--duration S] [RATE...]
if(TARGET pronk::services)
  add_executable(pronk_record_bench bench/record_bench.cpp)
  target_link_libraries(pronk_record_bench PRIVATE pronk::bag_runtime pronk::warnings)
endif()
