# SPDX-License-Identifier: MIT
# The `formwork` command-line tool: one file per subcommand.
add_executable(formwork main.cc info_command.cc plugins_command.cc deform_command.cc
                        curvature_command.cc curvature_processing_command.cc image_command.cc
                        panel_command.cc run_command.cc output_files.cc)
target_link_libraries(formwork PRIVATE formwork_engine CLI11::CLI11)
# Set-up allocates and frees hundreds of thousands of small objects (a cost function per
# residual block, Ceres' blocks): the fisheye image case spends about 0.1 s of CPU less with
# jemalloc than with glibc's malloc.
if(FORMWORK_USE_JEMALLOC)
  target_link_libraries(formwork PRIVATE PkgConfig::JEMALLOC)
endif()
# `curvature --render/--histogram` and `panel` use the VTK plots when they are built (with the GUI).
if(TARGET formwork_render)
  target_link_libraries(formwork PRIVATE formwork_render)
  target_compile_definitions(formwork PRIVATE FORMWORK_HAVE_RENDER)
endif()
# `run` embeds CPython (scripting/embed, added after this folder: tested by option, not target).
if(FORMWORK_BUILD_PYTHON)
  target_link_libraries(formwork PRIVATE formwork_python_embed)
  target_compile_definitions(formwork PRIVATE FORMWORK_HAVE_PYTHON)
endif()
set_target_properties(formwork PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
install(TARGETS formwork RUNTIME DESTINATION bin)
