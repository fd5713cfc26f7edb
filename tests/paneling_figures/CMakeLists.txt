# SPDX-License-Identifier: MIT
# Figure tests of the paneling chapter (thesis Fig. 4.5: mold reuse by k-means against the set
# cover) and of Appendix B (Fig. B.1: the 6D distance against the true registration error), with
# the panel type plugins of the build tree.
foreach(_test fig_4_5_test fig_b1_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc)
  add_dependencies(${_test} panel_plane panel_cylinder panel_paraboloid panel_torus panel_cubic)
endforeach()
