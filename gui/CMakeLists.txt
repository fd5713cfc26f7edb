# SPDX-License-Identifier: MIT
# formwork-gui: a Qt5 + VTK viewer on top of formwork_engine. This folder is the only place in
# Formwork that includes Qt; everything it shows comes from the same engine calls the CLI uses.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets OpenGL)
# Listing the components keeps VTK's config from searching for MPI, HDF5, Java and its Python.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore           # vtkPoints, vtkDoubleArray, vtkFloatArray, vtkIdTypeArray
  CommonDataModel      # vtkPolyData, vtkCellArray
  RenderingCore        # vtkRenderer, vtkActor, vtkPolyDataMapper, vtkLightKit, vtkCamera
  RenderingOpenGL2     # the OpenGL implementations behind RenderingCore's factories
  InteractionStyle     # vtkInteractorStyleTrackballCamera
  GUISupportQt)        # QVTKOpenGLNativeWidget

add_executable(formwork-gui
  command_line.cc
  main.cc
  main_window.cc
  mesh_to_vtk.cc
  mesh_view.cc
  screenshot.cc
  trackball_style.cc)
target_link_libraries(formwork-gui PRIVATE formwork_engine Qt5::Widgets Qt5::OpenGL
                      ${VTK_LIBRARIES})
# QT_NO_KEYWORDS: Qt's `slots` macro breaks Python.h, and an embedded console may join later.
target_compile_definitions(formwork-gui PRIVATE QT_NO_KEYWORDS)
target_compile_options(formwork-gui PRIVATE -Wall -Wextra)
set_target_properties(formwork-gui PROPERTIES
  AUTOMOC ON
  INSTALL_RPATH "$ORIGIN/../lib")
# Registers the OpenGL2 and interaction-style factory overrides; without it VTK hands out
# abstract base classes and the first render segfaults.
vtk_module_autoinit(TARGETS formwork-gui MODULES ${VTK_LIBRARIES})

install(TARGETS formwork-gui RUNTIME DESTINATION bin)
