# SPDX-License-Identifier: MIT
# The paneling report, the trimmed panels and their OBJ/MTL, and the paneling plots, on a
# hand-built result (plane and cylinder panels from the build tree's plugins) without running
# the paneling itself.
formwork_add_gtest(paneling_output_test SOURCES paneling_output_test.cc)
add_dependencies(paneling_output_test panel_plane panel_cylinder)

# The Python binding (formwork.panel, formwork.read_panel_design), against the build tree.
if(TARGET _formwork)
  set(_environment PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1 FORMWORK_PLUGIN_PATH=)
  if(TARGET formwork)
    list(APPEND _environment FORMWORK_CLI=$<TARGET_FILE:formwork>)
  endif()
  add_test(NAME paneling_output.python
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_paneling_python.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(paneling_output.python PROPERTIES ENVIRONMENT "${_environment}" TIMEOUT 300)
endif()

if(NOT TARGET formwork_render)
  return()
endif()
formwork_add_gtest(paneling_plots_test SOURCES paneling_plots_test.cc LIBRARIES formwork_render)
add_dependencies(paneling_plots_test panel_plane panel_cylinder)
set(_output ${CMAKE_CURRENT_BINARY_DIR}/png)
target_compile_definitions(paneling_plots_test PRIVATE FORMWORK_TEST_OUTPUT_DIR="${_output}")

find_program(FORMWORK_XVFB_RUN xvfb-run)
if(NOT FORMWORK_XVFB_RUN)
  message(STATUS "Formwork: paneling render smoke test skipped (needs xvfb-run)")
  return()
endif()
if(Python_EXECUTABLE)
  set(_python ${Python_EXECUTABLE})
else()
  set(_python /usr/bin/python3.11)
endif()
set(_checker ${PROJECT_SOURCE_DIR}/tests/gui/check_screenshot.py)
# -n 173 and the xvfb lock: as the curvature render test (tests/curvature_field).
add_test(NAME paneling_output.render
         COMMAND ${FORMWORK_XVFB_RUN} -a -n 173 -s "-screen 0 1280x800x24"
                 $<TARGET_FILE:paneling_plots_test> --gtest_filter=PanelingPlots.RendersPanelsAndHistogram)
add_test(NAME paneling_output.render.check
         COMMAND ${_python} ${_checker} ${_output}/paneling_panels.png --size 800x600 --min-colours 50
                 --min-mesh-fraction 0.02)
add_test(NAME paneling_output.histogram.check
         COMMAND ${_python} ${_checker} ${_output}/paneling_mold_reuse.png --size 800x600 --min-colours 4
                 --min-mesh-fraction 0.03)
set_tests_properties(paneling_output.render PROPERTIES
  FIXTURES_SETUP paneling_png
  TIMEOUT 120
  ENVIRONMENT "FORMWORK_PLUGIN_PATH="
  RESOURCE_LOCK xvfb)
set_tests_properties(paneling_output.render.check paneling_output.histogram.check PROPERTIES
  FIXTURES_REQUIRED paneling_png
  TIMEOUT 60)
