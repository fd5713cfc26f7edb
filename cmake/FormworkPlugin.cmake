# SPDX-License-Identifier: MIT
# formwork_add_plugin(<target> SOURCES ... [LIBRARIES ...]): a loadable plugin module.
#
# The same function serves the source tree and outside projects (installed as
# <prefix>/lib/cmake/Formwork/FormworkPlugin.cmake, included by find_package(Formwork)):
# - in the source tree it links formwork_engine and writes the module into the build tree's one
#   plugin folder (lib/formwork/plugins), so the build tree runs without installing;
# - outside it links the installed Formwork::engine and writes the module into
#   FORMWORK_PLUGIN_OUTPUT_DIR (default <build>/plugins): point FORMWORK_PLUGIN_PATH there.
# Either way `cmake --install` puts it into <prefix>/lib/formwork/plugins, the folder an engine
# installed in the same prefix searches by itself (engine/src/plugin_loader.cc).
#
# The module compiles the engine's installed plugin_api.h and version.h, so it carries the ABI
# and engine version of the engine it was built against; the loader refuses any other.
function(formwork_add_plugin target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "formwork_add_plugin(${target}): no SOURCES given")
  endif()
  if(TARGET formwork_engine)
    set(_engine formwork_engine)
    set(_output_dir ${FORMWORK_PLUGIN_BUILD_DIR})
  else()
    set(_engine Formwork::engine)
    if(NOT FORMWORK_PLUGIN_OUTPUT_DIR)
      set(FORMWORK_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
    endif()
    set(_output_dir ${FORMWORK_PLUGIN_OUTPUT_DIR})
  endif()
  if(NOT FORMWORK_PLUGIN_INSTALL_SUBDIR)
    set(FORMWORK_PLUGIN_INSTALL_SUBDIR lib/formwork/plugins)
  endif()
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${_engine} ${ARG_LIBRARIES})
  # Hidden visibility: only the FORMWORK_PLUGIN entry point is exported, so two modules' helper
  # symbols never meet (the loader opens modules RTLD_LOCAL as well). No "lib" prefix: the
  # module is named after the plugin, as `formwork plugins` lists it.
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${_output_dir}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  install(TARGETS ${target} LIBRARY DESTINATION ${FORMWORK_PLUGIN_INSTALL_SUBDIR})
endfunction()
