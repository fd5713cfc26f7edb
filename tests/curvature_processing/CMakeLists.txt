# SPDX-License-Identifier: MIT
# Curvature-domain processing (thesis 3.6): filters, the filters file, reconstruction and the
# score sigma (3.23) against Table 3.1.
formwork_add_gtest(curvature_filter_test SOURCES curvature_filter_test.cc)
formwork_add_gtest(curvature_processing_test SOURCES curvature_processing_test.cc)
# The reconstructions need the energy plugins of the build tree.
add_dependencies(curvature_processing_test energy_curvature energy_conformal energy_areal energy_position)
