# SPDX-License-Identifier: MIT
# Tests of the metric energy blocks energy.areal (3.8, 3.10) and energy.conformal (3.9, 3.11,
# 3.21), each plugin loaded from the build tree's plugin folder.
add_library(formwork_energy_test_support STATIC energy_test_support.cc)
target_link_libraries(formwork_energy_test_support PUBLIC formwork_engine GTest::gtest)
target_compile_definitions(formwork_energy_test_support PRIVATE
  FORMWORK_PLUGIN_BUILD_DIR="${FORMWORK_PLUGIN_BUILD_DIR}")

formwork_add_gtest(energy_areal_test SOURCES energy_areal_test.cc
                   LIBRARIES formwork_energy_test_support)
add_dependencies(energy_areal_test energy_areal)

# The conformal test also compiles the plugin's reference-triangle precomputation, to check the
# incircle construction of Fig. 3.10 directly (the plugin module exports only its entry point).
formwork_add_gtest(energy_conformal_test SOURCES energy_conformal_test.cc
                   ${PROJECT_SOURCE_DIR}/plugins/energy_conformal/reference_triangle.cc
                   LIBRARIES formwork_energy_test_support)
target_include_directories(energy_conformal_test PRIVATE
                           ${PROJECT_SOURCE_DIR}/plugins/energy_conformal)
add_dependencies(energy_conformal_test energy_conformal)

# Gauss-Newton iterations of the incircle against the cotangent form on one problem (3.4).
formwork_add_gtest(conformal_convergence_test SOURCES conformal_convergence_test.cc
                   LIBRARIES formwork_energy_test_support)
add_dependencies(conformal_convergence_test energy_conformal energy_areal)

# The shipped derivative checker on test-only blocks (one with a wrong Jacobian) and the
# metric energies.
formwork_add_gtest(derivative_check_test SOURCES derivative_check_test.cc
                   LIBRARIES formwork_energy_test_support)
add_dependencies(derivative_check_test energy_areal energy_conformal)
