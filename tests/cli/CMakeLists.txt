# SPDX-License-Identifier: MIT
# End-to-end tests of the `formwork` command line (pytest, driving the built binary).
add_test(NAME cli.pytest
         COMMAND /usr/bin/python3.11 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(cli.pytest PROPERTIES
  TIMEOUT 300
  ENVIRONMENT "FORMWORK_CLI=$<TARGET_FILE:formwork>;FORMWORK_TEST_MESH_DIR=${FORMWORK_MESH_DIR};FORMWORK_PLUGIN_PATH=")
