# SPDX-License-Identifier: MIT
# The example scripts of resources/sessions/ (issue 8, batch): each run with small arguments
# and its outputs checked, the runner's summary, and one script through `formwork run`.
# Under xvfb-run when it is there, so their PNG renders are checked as well.
if(NOT FORMWORK_BUILD_PYTHON OR NOT TARGET _formwork)
  return()
endif()
set(_environment PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1 FORMWORK_PLUGIN_PATH=)
if(TARGET formwork)
  list(APPEND _environment FORMWORK_CLI=$<TARGET_FILE:formwork>)
endif()
if(FORMWORK_HAVE_MESHES)
  list(APPEND _environment FORMWORK_TEST_MESH_DIR=${FORMWORK_MESH_DIR})
endif()
set(_pytest ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_examples.py)

find_program(FORMWORK_XVFB_RUN xvfb-run)
if(FORMWORK_XVFB_RUN AND TARGET formwork_render)
  # -n 173 and the xvfb lock: as the other render tests (tests/curvature_field).
  add_test(NAME examples.scripts
           COMMAND ${FORMWORK_XVFB_RUN} -a -n 173 -s "-screen 0 1280x800x24" ${_pytest}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(examples.scripts PROPERTIES RESOURCE_LOCK xvfb)
else()
  message(STATUS "Formwork: example scripts tested without renders (need xvfb-run and rendering)")
  add_test(NAME examples.scripts COMMAND ${_pytest} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()
set_tests_properties(examples.scripts PROPERTIES ENVIRONMENT "${_environment}" TIMEOUT 900)
