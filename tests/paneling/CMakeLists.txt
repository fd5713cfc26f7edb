# SPDX-License-Identifier: MIT
# Paneling (thesis chapter 4): local registration, the discrete and continuous steps, and whole
# runs on designs with known answers, with the panel type plugins of the build tree.
foreach(_test panel_registration_test paneling_test paneling_restrictions_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc)
  add_dependencies(${_test} panel_plane panel_cylinder panel_paraboloid panel_torus panel_cubic)
endforeach()

# Sharp features end to end: the crease case of scripts/make_panel_design.py through the CLI.
add_test(NAME paneling.creases
         COMMAND /usr/bin/python3.11 -m pytest -q -s -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_panel_creases.py)
set_tests_properties(paneling.creases PROPERTIES
  TIMEOUT 1200
  ENVIRONMENT "FORMWORK_CLI=$<TARGET_FILE:formwork>;FORMWORK_PLUGIN_PATH=")
