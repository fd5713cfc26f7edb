# SPDX-License-Identifier: MIT
# formwork_add_plugin(<target> SOURCES ...): a loadable module in the one plugin folder of the
# build tree (so the build tree runs without installing) and of the install tree.
function(formwork_add_plugin target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE formwork_engine ${ARG_LIBRARIES})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${FORMWORK_PLUGIN_BUILD_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  install(TARGETS ${target} LIBRARY DESTINATION ${FORMWORK_PLUGIN_INSTALL_SUBDIR})
endfunction()
