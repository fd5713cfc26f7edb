# SPDX-License-Identifier: MIT
# Tests of the constraint energy plugins (thesis Sec. 3.3.2), loaded from the build tree's plugin
# folder: Jacobians against finite differences, analytic fixtures and scale invariance.
foreach(_block length area normal_curvature path_curvature triangle_metric)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/energy_${_block}_test.cc)
    formwork_add_gtest(energy_${_block}_test SOURCES energy_${_block}_test.cc
                       LIBRARIES formwork_ceres_headers)
    add_dependencies(energy_${_block}_test energy_${_block})
  endif()
endforeach()
