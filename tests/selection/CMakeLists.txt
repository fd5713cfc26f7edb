# SPDX-License-Identifier: MIT
# Tests of the selectors and surface paths (issue 3, "Paths, patches and selections").
foreach(_test surface_path_test region_selection_test shortest_surface_path_test
        plane_section_test faces_inside_path_test bunny_selection_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc)
endforeach()
