# SPDX-License-Identifier: MIT
# The deformation pipeline: constraints files, hard and soft constraints, reports, end to end.
formwork_add_gtest(deformation_setup_test SOURCES deformation_setup_test.cc)
formwork_add_gtest(deformation_test SOURCES deformation_test.cc)
# The end-to-end runs need the energy plugins of the build tree.
add_dependencies(deformation_test energy_position energy_areal energy_conformal energy_length energy_area)
formwork_add_gtest(energy_problem_test SOURCES energy_problem_test.cc)
add_dependencies(energy_problem_test energy_conformal energy_length)
