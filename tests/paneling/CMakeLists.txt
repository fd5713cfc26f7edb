# SPDX-License-Identifier: MIT
# Paneling (thesis chapter 4): local registration, the discrete and continuous steps, and whole
# runs on designs with known answers, with the panel type plugins of the build tree.
foreach(_test panel_registration_test paneling_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc)
  add_dependencies(${_test} panel_plane panel_cylinder panel_paraboloid panel_torus panel_cubic)
endforeach()
