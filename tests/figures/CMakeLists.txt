# SPDX-License-Identifier: MIT
# The figures of thesis chapter 3 (Eigensatz 2010, Figs. 3.3 to 3.13) and the bad-input cases of
# issue 3 as end-to-end deformations with the build tree's energy plugins: each test prints its
# numbers and asserts them. About two minutes on two cores in all (CI budget).
foreach(_test figure_3_3_test figure_3_5_test figure_3_6_test figure_3_8_test figure_3_11_test
              figure_3_13_test bad_input_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc)
  # The end-to-end runs load the energy plugins of the build tree.
  add_dependencies(${_test} energy_position energy_areal energy_conformal energy_curvature
                   energy_length energy_area energy_normal_curvature energy_triangle_metric)
endforeach()
