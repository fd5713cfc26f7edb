# SPDX-License-Identifier: MIT
# Tests of the element-weighted set cover (thesis A.2): one executable per test file.
foreach(_test set_cover_test set_cover_random_test set_cover_capacity_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc)
endforeach()
