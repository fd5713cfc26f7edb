# SPDX-License-Identifier: MIT
# Tests of image I/O, atomic file writing and warping (thesis 3.5): one executable per test file.
foreach(_test atomic_file_test image_io_test image_session_test image_straight_start_test image_warp_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc ../engine/test_files.cc)
  target_include_directories(${_test} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../engine)
endforeach()
# The straight-line start is checked against the real energy blocks.
add_dependencies(image_straight_start_test energy_conformal energy_areal energy_path_curvature energy_position)
