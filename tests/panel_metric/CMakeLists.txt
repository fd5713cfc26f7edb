# SPDX-License-Identifier: MIT
# Tests of the 6D panel metric of Appendix B: one executable per test file.
foreach(_test panel_metric_test)
  formwork_add_gtest(${_test} SOURCES ${_test}.cc)
endforeach()
