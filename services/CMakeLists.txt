# pronk node runtime over Fast DDS 2.9 (docs/runtime.md).
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(OpenSSL REQUIRED)  # DDS-Security artifact checks (security.cpp)

add_library(pronk_runtime STATIC
  src/names.cpp
  src/qos.cpp
  src/log.cpp
  src/signals.cpp
  src/params.cpp
  src/time.cpp
  src/dds.cpp
  src/discovery_info.cpp
  src/ros_args.cpp
  src/security.cpp
  src/lifecycle.cpp
  src/convert.cpp)
add_library(pronk::runtime ALIAS pronk_runtime)
target_include_directories(pronk_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pronk_runtime
  PUBLIC pronk::msgs pronk::common fastrtps fastcdr Threads::Threads
  PRIVATE OpenSSL::Crypto pronk::warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
