# SPDX-License-Identifier: MIT
# formwork_render: offscreen VTK plots of per-vertex fields (colour-mapped render with a legend,
# log-scale histogram) and of panelings (panels by type, mold reuse histogram) for the CLI. No Qt;
# built with the GUI because it needs the same VTK.
# Listing the components keeps VTK's config from searching for MPI, HDF5, Java and its Python.
# GLOBAL: gui/ finds VTK again for its own components; with the targets already global, VTK's
# config sees them defined and does not create them twice.
find_package(VTK 9.1 REQUIRED GLOBAL COMPONENTS
  CommonCore               # vtkDoubleArray, vtkStringArray
  CommonColor              # vtkColorSeries (the type colours of stacked bars)
  CommonDataModel          # vtkPolyData, vtkCellArray, vtkTable
  ChartsCore               # vtkChartXY, vtkPlotBar, vtkAxis
  RenderingContext2D       # vtkContextActor, vtkContextScene
  RenderingContextOpenGL2  # the OpenGL context device behind vtkContextActor
  RenderingCore            # vtkRenderer, vtkActor, vtkColorTransferFunction, vtkWindowToImageFilter
  RenderingOpenGL2         # the OpenGL implementations behind RenderingCore's factories
  RenderingFreeType        # text of the legend and the chart axes
  RenderingAnnotation      # vtkScalarBarActor
  IOImage)                 # vtkPNGWriter
find_package(X11 REQUIRED)  # the display check before VTK opens a window

add_library(formwork_render STATIC src/curvature_plots.cc src/paneling_plots.cc src/window_png.cc src/display.cc)
target_include_directories(formwork_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(formwork_render PUBLIC formwork_engine PRIVATE ${VTK_LIBRARIES} X11::X11)
target_compile_options(formwork_render PRIVATE -Wall -Wextra)
# Linked into the Python extension (a shared module) as well as into executables.
set_target_properties(formwork_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Registers the OpenGL2, FreeType and context-device factory overrides in this library's own
# translation units, so whatever links it (the CLI, tests) gets working VTK objects.
vtk_module_autoinit(TARGETS formwork_render MODULES ${VTK_LIBRARIES})
