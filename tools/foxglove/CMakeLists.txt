# tools/foxglove: `pronk foxglove`, a Foxglove WebSocket server (protocol v1) for every DDS topic,
# on websocketpp + standalone asio (Debian libwebsocketpp-dev, libasio-dev). docs/tools.md.
if(NOT TARGET pronk::services)
  return()
endif()
find_package(websocketpp QUIET)
find_path(PRONK_ASIO_INCLUDE asio.hpp)
find_path(PRONK_WEBSOCKETPP_INCLUDE websocketpp/server.hpp)
if(NOT PRONK_ASIO_INCLUDE OR NOT PRONK_WEBSOCKETPP_INCLUDE)
  message(WARNING "tools/foxglove: libwebsocketpp-dev / libasio-dev missing (scripts/install_deps.sh); pronk-foxglove not built")
  return()
endif()

add_library(pronk_foxglove
  src/protocol.cpp
  src/schema.cpp
  src/server.cpp
  src/bridge.cpp)
add_library(pronk::foxglove ALIAS pronk_foxglove)
target_include_directories(pronk_foxglove PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${PRONK_ASIO_INCLUDE} ${PRONK_WEBSOCKETPP_INCLUDE})
target_compile_definitions(pronk_foxglove PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
target_link_libraries(pronk_foxglove
  PUBLIC pronk::services pronk::msgs
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads pronk::warnings)

add_executable(pronk-foxglove app/pronk_foxglove.cpp)
target_link_libraries(pronk-foxglove PRIVATE pronk::foxglove pronk::warnings)

# Forwarding latency / throughput for the 500 Hz joint-state stream (figures, not a test).
add_executable(bench_foxglove bench/bench_foxglove.cpp)
target_include_directories(bench_foxglove PRIVATE ${PRONK_ASIO_INCLUDE} ${PRONK_WEBSOCKETPP_INCLUDE})
target_compile_definitions(bench_foxglove PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
target_link_libraries(bench_foxglove PRIVATE pronk::foxglove nlohmann_json::nlohmann_json Threads::Threads pronk::warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/CMakeLists.txt)
  add_subdirectory(test)
endif()
