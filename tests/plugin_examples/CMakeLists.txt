# SPDX-License-Identifier: MIT
# The out-of-tree energy block example resources/plugin_examples/energy_bending, built against
# the installed package (fixture sdk_prefix of tests/sdk: `cmake --install` of this build into
# ${PROJECT_BINARY_DIR}/sdk-prefix) in ${PROJECT_BINARY_DIR}/sdk-examples/energy_bending, then:
#   sdk.energy_bending.derivatives  the example's own check (the shipped derivative checker);
#   sdk.energy_bending.pytest       used from a constraints file with the installed CLI and from
#                                   the installed Python module (make_energy, minimize,
#                                   check_derivatives).
# tests/sdk is configured after this folder (alphabetical order), so its variables are not set
# yet on a first configure: the prefix and the build script are named by their documented paths.
set(_sdk_prefix ${PROJECT_BINARY_DIR}/sdk-prefix)
set(_build_example ${PROJECT_SOURCE_DIR}/tests/sdk/build_example.cmake)
if(NOT EXISTS ${_build_example})
  message(STATUS "tests/plugin_examples: no SDK install fixture (tests/sdk/build_example.cmake); "
                 "the out-of-tree energy_bending example is not tested")
  return()
endif()

set(_bending_build ${PROJECT_BINARY_DIR}/sdk-examples/energy_bending)
add_test(NAME sdk.energy_bending.build
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/resources/plugin_examples/energy_bending
                 -DBINARY_DIR=${_bending_build} -DPREFIX=${_sdk_prefix}
                 -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${_build_example})
set_tests_properties(sdk.energy_bending.build PROPERTIES FIXTURES_REQUIRED sdk_prefix
                     FIXTURES_SETUP sdk_energy_bending TIMEOUT 300)

add_test(NAME sdk.energy_bending.derivatives
         COMMAND ${_bending_build}/energy_bending_check ${_bending_build}/plugins/energy_bending.so)
set_tests_properties(sdk.energy_bending.derivatives PROPERTIES
                     FIXTURES_REQUIRED "sdk_prefix;sdk_energy_bending" TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "energy.bending: passed")

if(FORMWORK_BUILD_PYTHON)
  add_test(NAME sdk.energy_bending.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -s -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_energy_bending.py)
  set_tests_properties(sdk.energy_bending.pytest PROPERTIES
    FIXTURES_REQUIRED "sdk_prefix;sdk_energy_bending" TIMEOUT 300
    ENVIRONMENT "FORMWORK_SDK_PREFIX=${_sdk_prefix};FORMWORK_SDK_BENDING_PLUGINS=${_bending_build}/plugins;FORMWORK_SDK_PYTHON_DIR=${_sdk_prefix}/${FORMWORK_PYTHON_INSTALL_DIR}/..;PYTHONDONTWRITEBYTECODE=1;FORMWORK_PLUGIN_PATH=")
endif()
