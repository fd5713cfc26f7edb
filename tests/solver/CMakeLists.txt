# SPDX-License-Identifier: MIT
# Solver tests: formwork::Solve (Gauss-Newton and Levenberg-Marquardt) on small problems with
# analytic Jacobians defined in test_problems.h.
formwork_add_gtest(solver_test SOURCES solver_test.cc LIBRARIES formwork_ceres_headers)
formwork_add_gtest(solver_robustness_test SOURCES solver_robustness_test.cc
                   LIBRARIES formwork_ceres_headers)
