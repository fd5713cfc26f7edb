# SPDX-License-Identifier: MIT
# The plugin SDK, tested as a user meets it: install this build into a prefix, build the
# out-of-tree example plugins against the installed package, use them from the installed CLI
# and Python module.
#
# Fixtures other tests reuse:
#   sdk_prefix      sdk.install: `cmake --install` of this build into FORMWORK_SDK_PREFIX
#                   (${PROJECT_BINARY_DIR}/sdk-prefix), replaced on every run. A test of
#                   another out-of-tree example declares FIXTURES_REQUIRED sdk_prefix and
#                   configures its project with -DCMAKE_PREFIX_PATH=${FORMWORK_SDK_PREFIX};
#                   tests/sdk/build_example.cmake does that for any example folder.
#   sdk_panel_cone  sdk.panel_cone.build: resources/plugin_examples/panel_cone built in
#                   ${PROJECT_BINARY_DIR}/sdk-examples/panel_cone (module in its plugins/).
set(FORMWORK_SDK_PREFIX ${PROJECT_BINARY_DIR}/sdk-prefix)
set(FORMWORK_SDK_PREFIX ${FORMWORK_SDK_PREFIX} PARENT_SCOPE)
set(FORMWORK_SDK_EXAMPLES_DIR ${PROJECT_BINARY_DIR}/sdk-examples)
set(FORMWORK_SDK_PREFIX ${FORMWORK_SDK_PREFIX} CACHE INTERNAL "Prefix the sdk.install test installs into")
set(FORMWORK_SDK_BUILD_EXAMPLE ${CMAKE_CURRENT_SOURCE_DIR}/build_example.cmake
    CACHE INTERNAL "cmake -P script: configure and build one out-of-tree example against the SDK prefix")

add_test(NAME sdk.install
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${FORMWORK_SDK_PREFIX}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_prefix.cmake)
set_tests_properties(sdk.install PROPERTIES FIXTURES_SETUP sdk_prefix TIMEOUT 300
                     RESOURCE_LOCK sdk_prefix_write)

set(_cone_build ${FORMWORK_SDK_EXAMPLES_DIR}/panel_cone)
add_test(NAME sdk.panel_cone.build
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/resources/plugin_examples/panel_cone
                 -DBINARY_DIR=${_cone_build} -DPREFIX=${FORMWORK_SDK_PREFIX}
                 -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/build_example.cmake)
set_tests_properties(sdk.panel_cone.build PROPERTIES FIXTURES_REQUIRED sdk_prefix
                     FIXTURES_SETUP sdk_panel_cone TIMEOUT 300)

if(FORMWORK_BUILD_PYTHON)
  add_test(NAME sdk.panel_cone.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -s -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_panel_cone.py)
  set_tests_properties(sdk.panel_cone.pytest PROPERTIES
    FIXTURES_REQUIRED "sdk_prefix;sdk_panel_cone" TIMEOUT 300
    ENVIRONMENT "FORMWORK_SDK_CMAKE=${CMAKE_COMMAND};FORMWORK_SDK_PREFIX=${FORMWORK_SDK_PREFIX};FORMWORK_SDK_CONE_PLUGINS=${_cone_build}/plugins;FORMWORK_SDK_PYTHON_DIR=${FORMWORK_SDK_PREFIX}/${FORMWORK_PYTHON_INSTALL_DIR}/..;FORMWORK_SOURCE_DIR=${PROJECT_SOURCE_DIR};FORMWORK_PLUGIN_PATH=")
endif()
