# SPDX-License-Identifier: MIT
# The Cohen-Steiner-Morvan curvature tensor (eq. 3.13) on analytic fixtures, and the plugin
# energy.curvature (eq. 3.12) with its A.1.2 derivatives checked against finite differences.
formwork_add_gtest(curvature_tensor_test SOURCES curvature_tensor_test.cc)

formwork_add_gtest(energy_curvature_test SOURCES energy_curvature_test.cc
                   LIBRARIES formwork_ceres_headers)
add_dependencies(energy_curvature_test energy_curvature)

# The same energy with the problem's per-evaluation cache (shared tensors) against without.
formwork_add_gtest(energy_curvature_cache_test SOURCES energy_curvature_cache_test.cc
                   LIBRARIES formwork_ceres_headers)
add_dependencies(energy_curvature_cache_test energy_curvature energy_conformal)
