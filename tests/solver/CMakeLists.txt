# SPDX-License-Identifier: MIT
# Solver tests: formwork::Solve (Gauss-Newton and Levenberg-Marquardt) on small problems with
# analytic Jacobians defined in test_problems.h.
formwork_add_gtest(solver_test SOURCES solver_test.cc LIBRARIES formwork_ceres_headers)
formwork_add_gtest(solver_robustness_test SOURCES solver_robustness_test.cc
                   LIBRARIES formwork_ceres_headers)
# The inexact linear solve's internals (engine/src) on a real J^T J of the energy plugins.
formwork_add_gtest(sparsified_cg_test SOURCES sparsified_cg_test.cc
                   LIBRARIES formwork_ceres_headers formwork_cholmod)
target_include_directories(sparsified_cg_test PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
add_dependencies(sparsified_cg_test energy_conformal energy_areal energy_curvature)
# CholmodNormalEquations' symbolic analysis on a thread of its own (engine/src).
formwork_add_gtest(cholmod_background_analysis_test SOURCES cholmod_background_analysis_test.cc
                   LIBRARIES formwork_cholmod)
target_include_directories(cholmod_background_analysis_test PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
