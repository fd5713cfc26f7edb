# SPDX-License-Identifier: MIT
# Tests of the input side of paneling (thesis chapter 4): the polygon layout reader, the design
# file and the shipped cost sets. One executable per test file.
foreach(_test polygon_layout_test paneling_design_test paneling_features_design_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc ../engine/test_files.cc)
  target_include_directories(${_test} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../engine)
endforeach()
