# SPDX-License-Identifier: MIT
# The per-vertex curvature field at several scales (formwork/curvature_field.h), the plots'
# display-independent parts, and the render smoke test of `formwork curvature --render
# --histogram` under Xvfb with a stdlib PNG check.
formwork_add_gtest(curvature_field_test SOURCES curvature_field_test.cc)

if(NOT TARGET formwork_render)
  return()
endif()
formwork_add_gtest(curvature_plots_test SOURCES curvature_plots_test.cc
                   LIBRARIES formwork_render)

find_program(FORMWORK_XVFB_RUN xvfb-run)
if(NOT FORMWORK_XVFB_RUN OR NOT FORMWORK_HAVE_MESHES OR NOT TARGET formwork)
  message(STATUS "Formwork: curvature render smoke test skipped (needs xvfb-run and the meshes)")
  return()
endif()
if(Python_EXECUTABLE)
  set(_python ${Python_EXECUTABLE})
else()
  set(_python /usr/bin/python3.11)
endif()
set(_render ${CMAKE_CURRENT_BINARY_DIR}/fandisk_mean.png)
set(_histogram ${CMAKE_CURRENT_BINARY_DIR}/fandisk_kappa2_histogram.png)
set(_checker ${PROJECT_SOURCE_DIR}/tests/gui/check_screenshot.py)
# Removing the previous PNGs first keeps the checks from passing on stale files.
add_test(NAME curvature_field.render.clean
         COMMAND ${CMAKE_COMMAND} -E rm -f ${_render} ${_histogram})
# -n 173: xvfb-run -a searches upwards from that display number. Other builds on the same
# machine start at the default 99, where concurrent xvfb-runs can pick the same number and
# one of them then talks to a server that goes away mid-render.
add_test(NAME curvature_field.render
         COMMAND ${FORMWORK_XVFB_RUN} -a -n 173 -s "-screen 0 1280x800x24"
                 $<TARGET_FILE:formwork> curvature ${FORMWORK_MESH_DIR}/fandisk.off --scale 2
                 --quantity mean --render ${_render} --histogram ${_histogram} --size 800x600)
add_test(NAME curvature_field.render.check
         COMMAND ${_python} ${_checker} ${_render} --size 800x600 --min-colours 200
                 --min-mesh-fraction 0.05)
# The histogram: bars, axes and labels on white; few colours, but far from blank.
add_test(NAME curvature_field.histogram.check
         COMMAND ${_python} ${_checker} ${_histogram} --size 800x600 --min-colours 3
                 --min-mesh-fraction 0.03)
set_tests_properties(curvature_field.render.clean PROPERTIES FIXTURES_SETUP curvature_png_clean)
set_tests_properties(curvature_field.render PROPERTIES
  FIXTURES_REQUIRED curvature_png_clean
  FIXTURES_SETUP curvature_png
  TIMEOUT 120
  # xvfb-run -a picks a display number by trial; parallel Xvfb starts can race for one.
  RESOURCE_LOCK xvfb)
set_tests_properties(curvature_field.render.check curvature_field.histogram.check PROPERTIES
  FIXTURES_REQUIRED curvature_png
  TIMEOUT 60)
