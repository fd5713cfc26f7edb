# SPDX-License-Identifier: MIT
# Per-sample thresholds of paneling (thesis 4.4, Figs. 4.14-4.16): visibility from ground
# paths, list and field inputs and their errors, and whole runs against global thresholds.
foreach(_test visibility_test adaptive_thresholds_test adaptive_paneling_test paneling_session_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc ../engine/test_files.cc)
  target_include_directories(${_test} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../engine
                             ${CMAKE_CURRENT_SOURCE_DIR}/../paneling)
endforeach()
add_dependencies(adaptive_paneling_test panel_plane panel_cylinder panel_paraboloid panel_torus panel_cubic)
add_dependencies(paneling_session_test panel_plane panel_cylinder)
