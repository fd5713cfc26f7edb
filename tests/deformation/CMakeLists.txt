# SPDX-License-Identifier: MIT
# The deformation pipeline: constraints files, hard and soft constraints, reports, end to end.
formwork_add_gtest(deformation_setup_test SOURCES deformation_setup_test.cc)
