# SPDX-License-Identifier: MIT
# pytest suite of the Python module, one ctest per test file so failures are reported per
# concept and ctest -j can spread them. Runs against the build tree's package.
if(NOT FORMWORK_BUILD_PYTHON)
  return()
endif()

file(GLOB _python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)

# A test-only energy module with a wrong Jacobian (test.scaled_jacobian) for
# test_derivative_check.py, in its own folder so only that test loads it.
set(FAKE_ENERGY_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/fake_energy_plugins)
add_library(fake_scaled_jacobian MODULE fake_energy/scaled_jacobian_energy.cc)
target_link_libraries(fake_scaled_jacobian PRIVATE formwork_engine)
set_target_properties(fake_scaled_jacobian PROPERTIES
  PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${FAKE_ENERGY_PLUGIN_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

set(_environment
  FORMWORK_TEST_FAKE_ENERGY_DIR=${FAKE_ENERGY_PLUGIN_DIR}
  PYTHONPATH=${PROJECT_BINARY_DIR}/python
  # Nothing written into the source tree (no __pycache__, see -p no:cacheprovider below).
  PYTHONDONTWRITEBYTECODE=1
  # Only the build tree's own plugins, whatever the developer's shell has set.
  FORMWORK_PLUGIN_PATH=
  FORMWORK_PLUGIN_BUILD_DIR=${FORMWORK_PLUGIN_BUILD_DIR})
# The CLI, to check that the Python dicts are exactly what `formwork ... --json` prints.
if(TARGET formwork)
  list(APPEND _environment FORMWORK_CLI=$<TARGET_FILE:formwork>)
endif()
if(FORMWORK_HAVE_MESHES)
  list(APPEND _environment FORMWORK_TEST_MESH_DIR=${FORMWORK_MESH_DIR})
endif()

foreach(_test IN LISTS _python_tests)
  get_filename_component(_name ${_test} NAME_WE)
  add_test(NAME python.${_name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${_test}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${_name} PROPERTIES ENVIRONMENT "${_environment}" TIMEOUT 300)
endforeach()
