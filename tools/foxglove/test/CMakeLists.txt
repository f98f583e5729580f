# Unit tests: protocol encoding, ros2msg schemas against idl/, the WebSocket server (loopback,
# websocketpp client) without DDS.
pronk_add_gtest(test_foxglove_unit
  SOURCES test_foxglove_unit.cpp
  LIBS pronk::foxglove nlohmann_json::nlohmann_json Threads::Threads
  TIMEOUT 60)
target_include_directories(test_foxglove_unit PRIVATE ${PRONK_ASIO_INCLUDE} ${PRONK_WEBSOCKETPP_INCLUDE})
target_compile_definitions(test_foxglove_unit PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_
  PRONK_IDL_DIR="${CMAKE_SOURCE_DIR}/idl")
