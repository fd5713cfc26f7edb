# SPDX-License-Identifier: MIT
# Subdivision-surface references of paneling: the limit surface and closest points on it
# (OpenSubdiv's own limit stencils as the independent check), design files with a cage, and a
# paneling run on the generated subd_roof design.
formwork_add_gtest(subdivision_surface_test SOURCES subdivision_surface_test.cc LIBRARIES formwork_opensubdiv)
formwork_add_gtest(subdivision_design_test SOURCES subdivision_design_test.cc)
target_compile_definitions(subdivision_design_test PRIVATE
  FORMWORK_MAKE_PANEL_DESIGN="${PROJECT_SOURCE_DIR}/scripts/make_panel_design.py")
add_dependencies(subdivision_design_test panel_plane panel_cylinder panel_paraboloid panel_torus panel_cubic)
