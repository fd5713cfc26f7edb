# SPDX-License-Identifier: MIT
# The Python module `formwork`: the compiled extension `_formwork` (pybind11) inside a small
# Python package that re-exports it. The package is assembled in ${PROJECT_BINARY_DIR}/python so
# that the build tree is importable with PYTHONPATH=<build>/python, without installing.
set(FORMWORK_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/formwork)
set(FORMWORK_PYTHON_PACKAGE_DIR ${FORMWORK_PYTHON_PACKAGE_DIR} PARENT_SCOPE)
set(FORMWORK_PYTHON_INSTALL_DIR
    lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages/formwork
    CACHE STRING "Install folder of the formwork Python package, relative to the prefix")

file(GLOB FORMWORK_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
pybind11_add_module(_formwork MODULE ${FORMWORK_PYTHON_SOURCES})
target_link_libraries(_formwork PRIVATE formwork_engine)
target_compile_options(_formwork PRIVATE -Wall -Wextra)
# formwork.render_mesh, render_histogram and panel(out=...)'s PNGs: the VTK plots, when built.
if(TARGET formwork_render)
  target_link_libraries(_formwork PRIVATE formwork_render)
  target_compile_definitions(_formwork PRIVATE FORMWORK_HAVE_RENDER)
endif()
# The extension sits in <build>/python/formwork and the engine in <build>/lib; installed, the
# package sits in <prefix>/lib/python3.x/site-packages/formwork, three levels below lib.
set_target_properties(_formwork PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${FORMWORK_PYTHON_PACKAGE_DIR}
  BUILD_RPATH "$<TARGET_FILE_DIR:formwork_engine>"
  INSTALL_RPATH "$ORIGIN/../../..")

# Pure-Python files of the package, copied at build time so edits reach the build tree on the
# next build (configure_file would only copy at configure time).
file(GLOB FORMWORK_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/formwork/*.py)
set(_copied)
foreach(_file IN LISTS FORMWORK_PYTHON_FILES)
  get_filename_component(_name ${_file} NAME)
  add_custom_command(
    OUTPUT ${FORMWORK_PYTHON_PACKAGE_DIR}/${_name}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${FORMWORK_PYTHON_PACKAGE_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_file} ${FORMWORK_PYTHON_PACKAGE_DIR}/${_name}
    DEPENDS ${_file}
    COMMENT "Copying formwork/${_name} into the build tree")
  list(APPEND _copied ${FORMWORK_PYTHON_PACKAGE_DIR}/${_name})
endforeach()
add_custom_target(formwork_python_package ALL DEPENDS ${_copied})
add_dependencies(_formwork formwork_python_package)

install(TARGETS _formwork LIBRARY DESTINATION ${FORMWORK_PYTHON_INSTALL_DIR})
install(FILES ${FORMWORK_PYTHON_FILES} DESTINATION ${FORMWORK_PYTHON_INSTALL_DIR})

# The embedded interpreter of `formwork run` and the GUI's console.
add_subdirectory(embed)
