# SPDX-License-Identifier: MIT
# formwork-gui: a Qt5 + VTK viewer on top of formwork_engine. This folder is the only place in
# Formwork that includes Qt; everything it shows comes from the same engine calls the CLI uses.
# GLOBAL: the imported targets must also resolve in tests/gui, which links formwork_gui_core.
find_package(Qt5 5.15 REQUIRED GLOBAL COMPONENTS Widgets OpenGL)
# Listing the components keeps VTK's config from searching for MPI, HDF5, Java and its Python.
find_package(VTK 9.1 REQUIRED GLOBAL COMPONENTS
  CommonCore           # vtkPoints, vtkDoubleArray, vtkFloatArray, vtkIdTypeArray
  CommonDataModel      # vtkPolyData, vtkCellArray
  RenderingCore        # vtkRenderer, vtkActor, vtkPolyDataMapper, vtkLightKit, vtkCamera
  RenderingOpenGL2     # the OpenGL implementations behind RenderingCore's factories
  RenderingAnnotation  # vtkScalarBarActor (the map legend)
  RenderingFreeType    # the text renderer behind the legend's labels
  InteractionStyle     # vtkInteractorStyleTrackballCamera
  GUISupportQt)        # QVTKOpenGLNativeWidget

# Everything but main() is a static library, so the widget tests in tests/gui link the very code
# the application runs.
add_library(formwork_gui_core STATIC
  command_line.cc
  main_window.cc
  mesh_to_vtk.cc
  mesh_view.cc
  open_file.cc
  parameter_form.cc
  python_console_echo.cc
  screenshot.cc
  trackball_style.cc)
# Constraint tools and weight painting (docs/gui.md, "Constraint tools and painting").
target_sources(formwork_gui_core PRIVATE
  constraint_dock.cc
  constraint_overlay.cc
  constraint_set.cc
  constraint_solver.cc
  paint_brush.cc
  paint_dock.cc
  paint_tool.cc
  tools/constraint_document_link.cc
  tools/curve_tool.cc
  tools/handle_tool.cc
  tools/selection_tool.cc
  tools/tool_docks.cc
  tools/view_picking.cc
  tools/view_update.cc)
# The workbench backbone: document and undo, settings, maps and their docks (docs/gui.md).
target_sources(formwork_gui_core PRIVATE
  color_map.cc
  document_solve.cc
  histogram_widget.cc
  map_range_panel.cc
  workbench_document.cc
  workbench_maps.cc
  workbench_settings.cc)
# The paneling view: run with progress and cancel, panels by type or mold, mold reuse, sample
# maps, painted and visibility-based kink thresholds, export (docs/gui.md, "Paneling").
target_sources(formwork_gui_core PRIVATE
  paneling_dock.cc
  paneling_ground_paths.cc
  paneling_histogram.cc
  paneling_runner.cc
  paneling_threshold_brush.cc
  paneling_thresholds.cc
  paneling_view.cc)
# The image mode: the photo textured in a 2D view, image constraints drawn on it, salience
# painting, deformation with progress and cancel, before/after, export (docs/gui.md, "Image mode").
target_sources(formwork_gui_core PRIVATE
  image_mode_dock.cc
  image_result.cc
  image_view.cc)
target_include_directories(formwork_gui_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formwork_gui_core PUBLIC formwork_engine Qt5::Widgets Qt5::OpenGL
                      ${VTK_LIBRARIES})
# QT_NO_KEYWORDS: Qt's `slots` macro breaks Python.h, and an embedded console may join later.
target_compile_definitions(formwork_gui_core PUBLIC QT_NO_KEYWORDS)
target_compile_options(formwork_gui_core PRIVATE -Wall -Wextra)
# The Python console dock and formwork.gui, with the embedded interpreter when the Python module
# is built; without it the console is simply absent (FORMWORK_GUI_HAVE_PYTHON undefined).
if(TARGET formwork_python_embed)
  target_sources(formwork_gui_core PRIVATE python_console.cc python_console_host.cc
                                           python_console_module.cc python_console_action_echo.cc)
  target_link_libraries(formwork_gui_core PUBLIC formwork_python_embed PRIVATE pybind11::embed)
  target_compile_definitions(formwork_gui_core PUBLIC FORMWORK_GUI_HAVE_PYTHON)
endif()
# FORMWORK_VTK_MODULES: the VTK modules above, for vtk_module_autoinit on targets elsewhere
# (tests/gui) that link this library.
set_target_properties(formwork_gui_core PROPERTIES
  AUTOMOC ON
  FORMWORK_VTK_MODULES "${VTK_LIBRARIES}")

add_executable(formwork-gui main.cc)
target_link_libraries(formwork-gui PRIVATE formwork_gui_core)
target_compile_options(formwork-gui PRIVATE -Wall -Wextra)
set_target_properties(formwork-gui PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
# Registers the OpenGL2 and interaction-style factory overrides; without it VTK hands out
# abstract base classes and the first render segfaults. The definitions it adds are PRIVATE,
# so every target with VTK rendering code needs it (tests linking formwork_gui_core too).
vtk_module_autoinit(TARGETS formwork_gui_core formwork-gui MODULES ${VTK_LIBRARIES})

install(TARGETS formwork-gui RUNTIME DESTINATION bin)
