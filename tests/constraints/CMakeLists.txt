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

# Every block in a real minimization (Ceres' Levenberg-Marquardt) with soft positions against
# rigid drift: the constrained quantity must reach its target.
formwork_add_gtest(constraint_solve_test SOURCES constraint_solve_test.cc LIBRARIES formwork_ceres_headers)
add_dependencies(constraint_solve_test energy_length energy_area energy_normal_curvature
                 energy_path_curvature energy_triangle_metric energy_position energy_conformal)
