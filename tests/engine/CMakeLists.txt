# SPDX-License-Identifier: MIT
# Tests of the engine's mesh core: one executable per test file.
foreach(_test mesh_test mesh_io_test mesh_io_errors_test mesh_defects_test geometry_test
        topology_test generators_test real_meshes_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc test_files.cc)
endforeach()
