# SPDX-License-Identifier: MIT
# The curved panel type plugins (panel.cylinder, panel.paraboloid, ...) loaded from the build
# tree's plugin folder: exact closest points, fits of known panels, errors, Taylor cubics.
foreach(_type cylinder paraboloid torus cubic)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/panel_${_type}_test.cc)
    formwork_add_gtest(panel_${_type}_test SOURCES panel_${_type}_test.cc)
    add_dependencies(panel_${_type}_test panel_${_type})
  endif()
endforeach()
