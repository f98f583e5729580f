# `cmake --install` into a temporary prefix, then the installed pronk plan / pronk sim run with
# the source and build trees hidden (a tmpfs over them in a private mount namespace).
if(TARGET pronk-plan AND TARGET pronk-sim AND TARGET pronk_cli)
  add_test(NAME install_relocatable
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(install_relocatable PROPERTIES TIMEOUT 600)
else()
  pronk_test_dependency_missing("tests/install: pronk-plan, pronk-sim or pronk missing (install_relocatable)")
endif()

# The install script's profiles: the demo profile leaves out the test-only packages, the test
# profile (make test, .ci/run) holds every package of the demo and bench profiles.
add_test(NAME install_deps_profiles COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deps_profiles_test.sh
                                            ${CMAKE_SOURCE_DIR}/scripts/install_deps.sh)
