cmake_minimum_required(VERSION 3.25)
project(pronk VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every executable lands in build/bin, every library in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Components can be switched off to build a subset while developing
# (cmake -DPRONK_COMPONENTS="common;planner"); the default builds everything.
set(PRONK_ALL_COMPONENTS common idl services planner sim learner hw_bridge tools tests)
set(PRONK_COMPONENTS "${PRONK_ALL_COMPONENTS}" CACHE STRING "Component folders to build")

# CI (make test / scripts/run_tests.sh) sets this ON: a test whose dependency is missing is then a
# configure error instead of a test that silently disappears from the suite.
option(PRONK_REQUIRE_ALL_TESTS "Fail configuration when any test dependency is missing" OFF)
# pronk_test_dependency_missing(<what is missing and which tests it disables>)
function(pronk_test_dependency_missing what)
  if(PRONK_REQUIRE_ALL_TESTS)
    message(FATAL_ERROR "PRONK_REQUIRE_ALL_TESTS: ${what}")
  else()
    message(WARNING "tests not registered: ${what}")
  endif()
endfunction()
if(PRONK_REQUIRE_ALL_TESTS)
  foreach(component IN LISTS PRONK_ALL_COMPONENTS)
    if(NOT component IN_LIST PRONK_COMPONENTS)
      pronk_test_dependency_missing("component '${component}' is not in PRONK_COMPONENTS")
    endif()
  endforeach()
endif()

add_library(pronk_warnings INTERFACE)
target_compile_options(pronk_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
add_library(pronk::warnings ALIAS pronk_warnings)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED CONFIG)  # flags of every executable (pronk/common/cli.hpp)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)
enable_testing()

# Tests that open DDS participants run inside their own network namespace.
set(PRONK_NETNS_WRAPPER ${CMAKE_SOURCE_DIR}/tests/netns_run.sh)

function(pronk_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main pronk::warnings)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
endfunction()

foreach(component IN LISTS PRONK_ALL_COMPONENTS)
  if(component IN_LIST PRONK_COMPONENTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

# cmake --install rules (cmake/pronk_install.cmake): programs, libraries, headers, data.
include(cmake/pronk_install.cmake)
