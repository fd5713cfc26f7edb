# SPDX-License-Identifier: MIT
# Tests of parameters, the plugin registry and loader (with fake modules), and the real plugins
# energy.position and panel.plane loaded from the build tree's plugin folder.

# Fake modules, one folder per case so each case can be loaded alone or all together.
set(FAKE_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/fake_plugins)
set(_fake_targets)
function(formwork_add_fake_plugin target case file_name)
  add_library(${target} MODULE fake/fake_plugin.cc)
  target_link_libraries(${target} PRIVATE formwork_engine)
  target_compile_definitions(${target} PRIVATE ${ARGN})
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME ${file_name}
    LIBRARY_OUTPUT_DIRECTORY ${FAKE_PLUGIN_DIR}/${case}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  set(_fake_targets ${_fake_targets} ${target} PARENT_SCOPE)
endfunction()

formwork_add_fake_plugin(fake_good good good FAKE_GOOD)
formwork_add_fake_plugin(fake_abi abi wrong_abi FAKE_WRONG_ABI)
formwork_add_fake_plugin(fake_engine_version engine_version wrong_engine FAKE_WRONG_ENGINE)
formwork_add_fake_plugin(fake_no_entry no_entry no_entry FAKE_NO_ENTRY)
formwork_add_fake_plugin(fake_dup_a duplicate dup_a FAKE_DUPLICATE FAKE_NAME="fake_dup_a")
formwork_add_fake_plugin(fake_dup_b duplicate dup_b FAKE_DUPLICATE FAKE_NAME="fake_dup_b")
formwork_add_fake_plugin(fake_throw_error throws throw_error FAKE_THROW=1)
formwork_add_fake_plugin(fake_throw_std throws throw_std FAKE_THROW=2)
formwork_add_fake_plugin(fake_throw_other throws throw_other FAKE_THROW=3)
# Not a shared object at all: the loader must report it, not crash.
file(WRITE ${FAKE_PLUGIN_DIR}/not_elf/bad.so "This is a text file, not a shared object.\n")

formwork_add_gtest(parameter_test SOURCES parameter_test.cc)
formwork_add_gtest(plugin_registry_test SOURCES plugin_registry_test.cc)

formwork_add_gtest(plugin_loader_test SOURCES plugin_loader_test.cc)
target_compile_definitions(plugin_loader_test PRIVATE FORMWORK_FAKE_PLUGIN_DIR="${FAKE_PLUGIN_DIR}")
add_dependencies(plugin_loader_test ${_fake_targets} energy_position panel_plane)

formwork_add_gtest(energy_position_test SOURCES energy_position_test.cc
                   LIBRARIES formwork_ceres_headers)
add_dependencies(energy_position_test energy_position)

formwork_add_gtest(panel_plane_test SOURCES panel_plane_test.cc)
add_dependencies(panel_plane_test panel_plane)
