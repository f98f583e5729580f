# pronk's own code generation for the ROS 2 interface packages in this folder.
# (Each package folder also has an ament CMakeLists.txt for colcon users; this file does not
# use them.) .msg/.srv -> rosidl translate -> guarded .idl -> fastddsgen -> library pronk::msgs.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(PRONK_ROSIDL rosidl REQUIRED)
find_program(PRONK_FASTDDSGEN fastddsgen REQUIRED)
set(PRONK_PYTHON3 /usr/bin/python3 CACHE FILEPATH "Python with Debian's rosidl")

# Order matters only for readability; dependencies are resolved through the include root.
set(PRONK_MSG_PACKAGES
  builtin_interfaces std_msgs geometry_msgs sensor_msgs tf2_msgs diagnostic_msgs rosgraph_msgs
  lifecycle_msgs rmw_dds_common pronk_msgs)

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_sources)
set(gen_headers)
set(interface_files)
set(pkg_args)
foreach(pkg IN LISTS PRONK_MSG_PACKAGES)
  set(pkg_dir ${CMAKE_CURRENT_SOURCE_DIR}/${pkg})
  list(APPEND pkg_args ${pkg}=${pkg_dir})
  foreach(sub msg srv)
    file(GLOB files CONFIGURE_DEPENDS ${pkg_dir}/${sub}/*.${sub})
    list(SORT files)
    foreach(f IN LISTS files)
      get_filename_component(n ${f} NAME_WE)
      list(APPEND interface_files ${f})
      set(base ${gen_dir}/cpp/${pkg}/${sub}/${n})
      list(APPEND gen_sources ${base}.cxx ${base}PubSubTypes.cxx)
      list(APPEND gen_headers ${base}.h ${base}PubSubTypes.h)
    endforeach()
  endforeach()
endforeach()
list(APPEND gen_sources ${gen_dir}/cpp/pronk_msgs_registry.cpp)
list(APPEND gen_headers ${gen_dir}/cpp/pronk/msgs/all.hpp)

add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${PRONK_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/pronk_idl_gen.py
          --out ${gen_dir} --rosidl ${PRONK_ROSIDL} --fastddsgen ${PRONK_FASTDDSGEN} ${pkg_args}
  DEPENDS ${interface_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/pronk_idl_gen.py
  COMMENT "Generating pronk messages (rosidl translate + fastddsgen)"
  VERBATIM)
add_custom_target(pronk_msgs_generate DEPENDS ${gen_sources} ${gen_headers})

add_library(pronk_msgs_cpp STATIC ${gen_sources} src/type_registry.cpp)
add_library(pronk::msgs ALIAS pronk_msgs_cpp)
add_dependencies(pronk_msgs_cpp pronk_msgs_generate)
target_include_directories(pronk_msgs_cpp PUBLIC
  ${gen_dir}/cpp ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pronk_msgs_cpp PUBLIC fastrtps fastcdr)
# fastddsgen output is not warning-clean; keep pronk::warnings off for it.

# rosidl IDL root (pkg/msg/Name.idl, with include guards) for other generators (Cyclone idlc test).
set(PRONK_IDL_ROOT ${gen_dir}/idl CACHE INTERNAL "rosidl-translated IDL of the pronk messages")
set(PRONK_MSG_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "idl/ source folder")
