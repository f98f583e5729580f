# The `pronk` command and its foundation subcommands (pronk-launch, pronk-topic).
add_executable(pronk_cli pronk.cpp)
set_target_properties(pronk_cli PROPERTIES OUTPUT_NAME pronk)
target_link_libraries(pronk_cli PRIVATE pronk::warnings)

add_executable(pronk_launch launch.cpp)
set_target_properties(pronk_launch PROPERTIES OUTPUT_NAME pronk-launch)
target_link_libraries(pronk_launch PRIVATE yaml-cpp pronk::warnings)

if(TARGET pronk::runtime)
  add_executable(pronk_topic topic.cpp)
  set_target_properties(pronk_topic PROPERTIES OUTPUT_NAME pronk-topic)
  target_link_libraries(pronk_topic PRIVATE pronk::runtime pronk::warnings)
endif()

# `pronk security`: SROS2-compatible keystore tools (OpenSSL, tinyxml2; docs/security.md).
find_package(OpenSSL REQUIRED)
find_package(tinyxml2 REQUIRED)
add_executable(pronk_security security.cpp)
set_target_properties(pronk_security PROPERTIES OUTPUT_NAME pronk-security)
target_link_libraries(pronk_security PRIVATE OpenSSL::Crypto tinyxml2::tinyxml2 pronk::warnings)
