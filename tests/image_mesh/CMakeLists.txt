# SPDX-License-Identifier: MIT
# Tests of the triangulation of the image domain (TriangulateImage): one executable per file.
foreach(_test image_mesh_test image_mesh_errors_test image_mesh_degenerate_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc)
endforeach()
