# SPDX-License-Identifier: MIT
# `formwork run` (the embedded interpreter, scripting/embed) and the Python renders
# (render_mesh, render_histogram, panel(out=...)), against the build tree.
if(NOT FORMWORK_BUILD_PYTHON OR NOT TARGET _formwork)
  return()
endif()
set(_environment PYTHONDONTWRITEBYTECODE=1 FORMWORK_PLUGIN_PATH= FORMWORK_CLI=$<TARGET_FILE:formwork>
                 FORMWORK_PYTHON_EXECUTABLE=${Python_EXECUTABLE})

# The Interpreter's contract for hosts that keep it (the GUI's console): several scripts in one.
formwork_add_gtest(python_embed_test SOURCES python_embed_test.cc LIBRARIES formwork_python_embed)

# No PYTHONPATH: `formwork run` must find the package from the engine library itself.
add_test(NAME scripting.run
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_run.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(scripting.run PROPERTIES ENVIRONMENT "${_environment}" TIMEOUT 300)

if(NOT TARGET formwork_render)
  return()
endif()
find_program(FORMWORK_XVFB_RUN xvfb-run)
if(NOT FORMWORK_XVFB_RUN)
  message(STATUS "Formwork: Python render tests skipped (need xvfb-run)")
  return()
endif()
# -n 173 and the xvfb lock: as the other render tests (tests/curvature_field).
add_test(NAME scripting.render
         COMMAND ${FORMWORK_XVFB_RUN} -a -n 173 -s "-screen 0 1280x800x24"
                 ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_render.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(scripting.render PROPERTIES
  ENVIRONMENT "${_environment};PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  TIMEOUT 300
  RESOURCE_LOCK xvfb)
