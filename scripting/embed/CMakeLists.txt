# SPDX-License-Identifier: MIT
# formwork_python_embed: the embedded CPython that runs scripts (`formwork run`, the GUI's
# console). Static, linked into the host program; the `formwork` package it imports brings the
# extension module, which shares the host's engine library.
add_library(formwork_python_embed STATIC src/python_embed.cc src/python_console.cc)
target_include_directories(formwork_python_embed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(formwork_python_embed PUBLIC formwork_engine PRIVATE pybind11::embed ${CMAKE_DL_LIBS})
# Where the package is found relative to the engine library once installed: the parent folder of
# FORMWORK_PYTHON_INSTALL_DIR (lib/python3.x/site-packages), relative to the prefix.
get_filename_component(_site_subdir ${FORMWORK_PYTHON_INSTALL_DIR} DIRECTORY)
target_compile_definitions(formwork_python_embed PRIVATE
  FORMWORK_PYTHON_EXECUTABLE="${Python_EXECUTABLE}"
  FORMWORK_PYTHON_SITE_SUBDIR="${_site_subdir}")
target_compile_options(formwork_python_embed PRIVATE -Wall -Wextra)
# Scripts import the extension: whoever links this library needs it (and the package files) built.
add_dependencies(formwork_python_embed _formwork)
