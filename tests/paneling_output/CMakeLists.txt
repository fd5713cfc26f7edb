# SPDX-License-Identifier: MIT
# The paneling report, the trimmed panels and their OBJ/MTL on hand-built results (plane and
# cylinder panels from the build tree's plugins), without running the paneling itself.
formwork_add_gtest(paneling_output_test SOURCES paneling_output_test.cc)
add_dependencies(paneling_output_test panel_plane panel_cylinder)
