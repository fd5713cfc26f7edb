# SPDX-License-Identifier: MIT
# gtest executables (one per test file), pytest, GUI smoke tests, fake plugin modules.
include(GoogleTest)

# formwork_add_gtest(<name> SOURCES ... [LIBRARIES ...]): one executable per test file.
function(formwork_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE formwork_engine GTest::gtest GTest::gtest_main
                        ${ARG_LIBRARIES})
  # tests/support: helpers every test may use (build_tree_plugins.h).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    FORMWORK_TEST_MESH_DIR="${FORMWORK_MESH_DIR}"
    FORMWORK_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FORMWORK_PLUGIN_BUILD_DIR="${FORMWORK_PLUGIN_BUILD_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "FORMWORK_PLUGIN_PATH=")
endfunction()

file(GLOB _test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir IN LISTS _test_dirs)
  if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
