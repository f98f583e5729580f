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
