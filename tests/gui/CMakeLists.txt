# SPDX-License-Identifier: MIT
# Smoke tests of formwork-gui. The rendering test runs under Xvfb (Debian's VTK has no
# offscreen backend) and checks the saved PNG with a stdlib-only Python checker; the command
# line cases run with no display at all, which they must not need.
if(NOT TARGET formwork-gui)
  return()
endif()

if(Python_EXECUTABLE)
  set(_python ${Python_EXECUTABLE})
else()
  find_program(FORMWORK_GUI_TEST_PYTHON python3.11 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  set(_python ${FORMWORK_GUI_TEST_PYTHON})
endif()
set(_gui $<TARGET_FILE:formwork-gui>)
set(_case ${_python} ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_case.py)

# --- Command line, without a display -----------------------------------------------------
# A mesh file that exists but ends before its vertices do.
set(_broken_mesh ${CMAKE_CURRENT_BINARY_DIR}/broken.off)
file(WRITE ${_broken_mesh} "OFF\n4 2 0\n0 0 0\n1 0 0\n")
set(_missing_mesh ${CMAKE_CURRENT_BINARY_DIR}/no_such_mesh.off)
set(_unwritten_png ${CMAKE_CURRENT_BINARY_DIR}/must_not_exist.png)

add_test(NAME gui.bad_mesh.missing
         COMMAND ${_case} --nonzero --stderr-one-line --stderr-contains no_such_mesh.off
                 --absent ${_unwritten_png}
                 -- ${_gui} ${_missing_mesh} --screenshot ${_unwritten_png})
add_test(NAME gui.bad_mesh.truncated
         COMMAND ${_case} --nonzero --stderr-one-line --stderr-contains broken.off
                 --absent ${_unwritten_png}
                 -- ${_gui} ${_broken_mesh} --screenshot ${_unwritten_png})
add_test(NAME gui.help
         COMMAND ${_case} --exit-code 0 --stdout-contains=--screenshot --stdout-contains=--size
                 -- ${_gui} --help)
add_test(NAME gui.usage.bad_size
         COMMAND ${_case} --exit-code 2 --stderr-one-line --stderr-contains=--size
                 -- ${_gui} --size 12 ${_missing_mesh})
add_test(NAME gui.usage.screenshot_without_mesh
         COMMAND ${_case} --exit-code 2 --stderr-one-line --stderr-contains MESH
                 -- ${_gui} --screenshot ${_unwritten_png})
set_tests_properties(gui.bad_mesh.missing gui.bad_mesh.truncated gui.help gui.usage.bad_size
                     gui.usage.screenshot_without_mesh PROPERTIES
  TIMEOUT 60
  # No DISPLAY proves these paths never need an X server.
  ENVIRONMENT_MODIFICATION "DISPLAY=unset:;QT_QPA_PLATFORM=unset:")

# --- Rendering under Xvfb -----------------------------------------------------------------
find_program(FORMWORK_XVFB_RUN xvfb-run)
if(NOT FORMWORK_XVFB_RUN)
  message(STATUS "Formwork: xvfb-run not found; GUI rendering tests are skipped")
  return()
endif()

# Widget-level tests of the GUI's parts (one gtest executable, run whole under Xvfb: gtest
# test discovery would start it without a display).
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
add_executable(gui_widgets_test gui_widgets_test.cc gui_test_main.cc)
target_link_libraries(gui_widgets_test PRIVATE formwork_gui_core Qt5::Test GTest::gtest)
set_target_properties(gui_widgets_test PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
get_target_property(_vtk_modules formwork_gui_core FORMWORK_VTK_MODULES)
vtk_module_autoinit(TARGETS gui_widgets_test MODULES ${_vtk_modules})
add_test(NAME gui.widgets
         COMMAND ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                 $<TARGET_FILE:gui_widgets_test> --gtest_color=no)
set_tests_properties(gui.widgets PROPERTIES
  TIMEOUT 120
  RESOURCE_LOCK xvfb
  ENVIRONMENT "QT_QPA_PLATFORM=xcb")

# Generated parameter controls on every registered energy block and panel type, and on the
# out-of-tree examples, built here from their sources as modules of a folder of their own (not
# the build tree's plugin folder, which other tests list).
set(_example_plugins ${CMAKE_CURRENT_BINARY_DIR}/example_plugins)
set(_example_plugin_targets)
foreach(_example panel_cone energy_bending)
  add_library(gui_example_${_example} MODULE
              ${PROJECT_SOURCE_DIR}/resources/plugin_examples/${_example}/${_example}.cc)
  target_link_libraries(gui_example_${_example} PRIVATE formwork_engine)
  set_target_properties(gui_example_${_example} PROPERTIES
    PREFIX "" OUTPUT_NAME ${_example}
    LIBRARY_OUTPUT_DIRECTORY ${_example_plugins}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  list(APPEND _example_plugin_targets gui_example_${_example})
endforeach()
add_executable(gui_parameter_form_test parameter_form_test.cc gui_test_main.cc)
target_link_libraries(gui_parameter_form_test PRIVATE formwork_gui_core Qt5::Test GTest::gtest)
target_include_directories(gui_parameter_form_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(gui_parameter_form_test PRIVATE
  FORMWORK_PLUGIN_BUILD_DIR="${FORMWORK_PLUGIN_BUILD_DIR}"
  FORMWORK_GUI_EXAMPLE_PLUGIN_DIR="${_example_plugins}")
add_dependencies(gui_parameter_form_test ${_example_plugin_targets})
set_target_properties(gui_parameter_form_test PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
vtk_module_autoinit(TARGETS gui_parameter_form_test MODULES ${_vtk_modules})
add_test(NAME gui.parameter_form
         COMMAND ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                 $<TARGET_FILE:gui_parameter_form_test> --gtest_color=no)
set_tests_properties(gui.parameter_form PROPERTIES
  TIMEOUT 120 RESOURCE_LOCK xvfb
  ENVIRONMENT "QT_QPA_PLATFORM=xcb;FORMWORK_PLUGIN_PATH=")

# The Python console dock, when the GUI has the embedded interpreter; the screenshot it saves
# is checked by the stdlib checker as the application's are.
if(TARGET formwork_python_embed)
  set(_console_png ${CMAKE_CURRENT_BINARY_DIR}/python_console.png)
  add_executable(gui_python_console_test python_console_test.cc python_console_host_test.cc
                                         python_console_echo_test.cc strip_design.cc gui_test_main.cc)
  target_link_libraries(gui_python_console_test PRIVATE formwork_gui_core Qt5::Test GTest::gtest)
  target_compile_definitions(gui_python_console_test PRIVATE FORMWORK_GUI_CONSOLE_PNG="${_console_png}")
  set_target_properties(gui_python_console_test PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  vtk_module_autoinit(TARGETS gui_python_console_test MODULES ${_vtk_modules})
  add_test(NAME gui.python_console.clean COMMAND ${CMAKE_COMMAND} -E rm -f ${_console_png})
  add_test(NAME gui.python_console
           COMMAND ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                   $<TARGET_FILE:gui_python_console_test> --gtest_color=no)
  add_test(NAME gui.python_console.screenshot_check
           COMMAND ${_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_screenshot.py ${_console_png}
                   --min-colours 20 --min-mesh-fraction 0.01)
  set_tests_properties(gui.python_console.clean PROPERTIES FIXTURES_SETUP gui_console_clean)
  set_tests_properties(gui.python_console PROPERTIES
    FIXTURES_REQUIRED gui_console_clean FIXTURES_SETUP gui_console_png
    TIMEOUT 120 RESOURCE_LOCK xvfb
    # The plugins of this build only, and no user start-up file run into the console.
    ENVIRONMENT "QT_QPA_PLATFORM=xcb;FORMWORK_PLUGIN_PATH=;PYTHONSTARTUP=")
  set_tests_properties(gui.python_console.screenshot_check PROPERTIES
    FIXTURES_REQUIRED gui_console_png TIMEOUT 60)
endif()

# The image mode on a synthetic photo (gui_image_test.cc): the textured 2D view, a line and
# pins drawn by clicks, salience painted with a drag, a deformation with cancel, before and
# after, export; a screenshot of each state, checked afterwards.
set(_image_shots ${CMAKE_CURRENT_BINARY_DIR}/image_shots)
file(MAKE_DIRECTORY ${_image_shots})
set(_image_pngs image_photo.png image_constraints.png image_salience.png image_compare.png)
add_executable(gui_image_test gui_image_test.cc gui_test_main.cc)
target_link_libraries(gui_image_test PRIVATE formwork_gui_core Qt5::Test GTest::gtest)
target_compile_definitions(gui_image_test PRIVATE FORMWORK_GUI_IMAGE_SHOT_DIR="${_image_shots}")
set_target_properties(gui_image_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
vtk_module_autoinit(TARGETS gui_image_test MODULES ${_vtk_modules})
# The deformation needs these energy blocks, built against this engine.
add_dependencies(gui_image_test energy_conformal energy_areal energy_position energy_path_curvature
                 energy_length energy_area)
add_test(NAME gui.image.clean COMMAND ${CMAKE_COMMAND} -E rm -f ${_image_pngs} image_central.png
         WORKING_DIRECTORY ${_image_shots})
add_test(NAME gui.image
         COMMAND ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                 $<TARGET_FILE:gui_image_test> --gtest_color=no)
set_tests_properties(gui.image.clean PROPERTIES FIXTURES_SETUP gui_image_clean)
set_tests_properties(gui.image PROPERTIES
  FIXTURES_REQUIRED gui_image_clean FIXTURES_SETUP gui_image_png
  TIMEOUT 300 RESOURCE_LOCK xvfb
  ENVIRONMENT "QT_QPA_PLATFORM=xcb;FORMWORK_PLUGIN_PATH=")
foreach(_png IN LISTS _image_pngs)
  add_test(NAME gui.image.check.${_png}
           COMMAND ${_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_screenshot.py ${_image_shots}/${_png}
                   --size 640x480 --min-colours 100 --min-mesh-fraction 0.05)
  set_tests_properties(gui.image.check.${_png} PROPERTIES FIXTURES_REQUIRED gui_image_png TIMEOUT 60)
endforeach()
# The main window's own view with the photo textured (its size is the window's layout's).
add_test(NAME gui.image.check.image_central.png
         COMMAND ${_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_screenshot.py ${_image_shots}/image_central.png
                 --min-colours 100 --min-mesh-fraction 0.05)
set_tests_properties(gui.image.check.image_central.png PROPERTIES FIXTURES_REQUIRED gui_image_png TIMEOUT 60)

# The paneling view (gui_paneling_test.cc) on a small design the test writes: a run through the
# dock with its signals, panel types and molds as drawn, the mold-reuse histogram, sample maps,
# save, export, undo, cancel, a kink-threshold stroke and ground-path visibility; screenshots
# checked afterwards.
set(_paneling_shots ${CMAKE_CURRENT_BINARY_DIR}/paneling_shots)
file(MAKE_DIRECTORY ${_paneling_shots})
set(_paneling_pngs paneling_types.png paneling_kink.png paneling_painted.png paneling_visibility.png)
add_executable(gui_paneling_test gui_paneling_test.cc strip_design.cc gui_test_main.cc)
target_link_libraries(gui_paneling_test PRIVATE formwork_gui_core Qt5::Test GTest::gtest)
target_compile_definitions(gui_paneling_test PRIVATE FORMWORK_GUI_PANELING_SHOT_DIR="${_paneling_shots}")
set_target_properties(gui_paneling_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
vtk_module_autoinit(TARGETS gui_paneling_test MODULES ${_vtk_modules})
add_test(NAME gui.paneling.clean COMMAND ${CMAKE_COMMAND} -E rm -f ${_paneling_pngs}
         WORKING_DIRECTORY ${_paneling_shots})
add_test(NAME gui.paneling
         COMMAND ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                 $<TARGET_FILE:gui_paneling_test> --gtest_color=no)
set_tests_properties(gui.paneling.clean PROPERTIES FIXTURES_SETUP gui_paneling_clean)
set_tests_properties(gui.paneling PROPERTIES
  FIXTURES_REQUIRED gui_paneling_clean FIXTURES_SETUP gui_paneling_png
  TIMEOUT 600 RESOURCE_LOCK xvfb
  # The panel types of this build only (the engine's plugin folder).
  ENVIRONMENT "QT_QPA_PLATFORM=xcb;FORMWORK_PLUGIN_PATH=")
foreach(_png IN LISTS _paneling_pngs)
  add_test(NAME gui.paneling.check.${_png}
           COMMAND ${_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_screenshot.py ${_paneling_shots}/${_png}
                   --size 640x480 --min-colours 20 --min-mesh-fraction 0.05)
  set_tests_properties(gui.paneling.check.${_png} PROPERTIES FIXTURES_REQUIRED gui_paneling_png TIMEOUT 60)
endforeach()

if(NOT FORMWORK_HAVE_MESHES)
  return()
endif()

# The smoke test of the application itself: a real mesh, the command line CI would use.
set(_screenshot ${CMAKE_CURRENT_BINARY_DIR}/bunny00.png)
set(_screenshot_size 800x600)
# Removing the previous PNG first keeps the checker from passing on a stale file.
add_test(NAME gui.screenshot.bunny00.clean
         COMMAND ${CMAKE_COMMAND} -E rm -f ${_screenshot})
add_test(NAME gui.screenshot.bunny00
         COMMAND ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                 ${_gui} ${FORMWORK_MESH_DIR}/bunny00.off
                 --screenshot ${_screenshot} --size ${_screenshot_size})
add_test(NAME gui.screenshot.bunny00.check
         COMMAND ${_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_screenshot.py ${_screenshot}
                 --size ${_screenshot_size} --min-colours 200 --min-mesh-fraction 0.05)
set_tests_properties(gui.screenshot.bunny00.clean PROPERTIES
  FIXTURES_SETUP gui_bunny00_clean)
set_tests_properties(gui.screenshot.bunny00 PROPERTIES
  FIXTURES_REQUIRED gui_bunny00_clean
  FIXTURES_SETUP gui_bunny00_png
  TIMEOUT 120
  # xvfb-run -a picks a free display number by trial; parallel Xvfb starts can race for one.
  # Other Xvfb tests should take the same lock.
  RESOURCE_LOCK xvfb
  # The default xcb platform: "offscreen" renders VTK black.
  ENVIRONMENT "QT_QPA_PLATFORM=xcb")
set_tests_properties(gui.screenshot.bunny00.check PROPERTIES
  FIXTURES_REQUIRED gui_bunny00_png
  TIMEOUT 60)

# A mesh session file (docs/sessions.md) opens like its mesh; a paneling session opens its
# design, and one whose design is missing fails with one line naming the design file.
set(_session ${CMAKE_CURRENT_BINARY_DIR}/fandisk.session.json)
file(WRITE ${_session} "{\"format\": \"formwork.session\", \"version\": 1, \"kind\": \"mesh\", \"source\": \"${FORMWORK_MESH_DIR}/fandisk.off\"}\n")
set(_design_session ${CMAKE_CURRENT_BINARY_DIR}/roof.session.json)
file(WRITE ${_design_session} "{\"format\": \"formwork.session\", \"version\": 1, \"kind\": \"paneling\", \"source\": \"roof.json\"}\n")
set(_session_png ${CMAKE_CURRENT_BINARY_DIR}/fandisk_session.png)
add_test(NAME gui.screenshot.session.clean COMMAND ${CMAKE_COMMAND} -E rm -f ${_session_png})
add_test(NAME gui.screenshot.session
         COMMAND ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                 ${_gui} ${_session} --screenshot ${_session_png} --size 640x480)
add_test(NAME gui.screenshot.session.check
         COMMAND ${_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_screenshot.py ${_session_png}
                 --size 640x480 --min-colours 100 --min-mesh-fraction 0.05)
set_tests_properties(gui.screenshot.session.clean PROPERTIES FIXTURES_SETUP gui_session_clean)
set_tests_properties(gui.screenshot.session.check PROPERTIES FIXTURES_REQUIRED gui_session_png TIMEOUT 60)
add_test(NAME gui.bad_session.missing_design
         COMMAND ${_case} --nonzero --stderr-one-line --stderr-contains roof.json
                 --absent ${_unwritten_png}
                 -- ${_gui} ${_design_session} --screenshot ${_unwritten_png})
# --map energy needs a solved mesh session: on an unsolved one it fails and writes no
# screenshot (stderr also holds Qt's note on XDG_RUNTIME_DIR under Xvfb); an energy map
# without a term name is a usage error.
add_test(NAME gui.map.energy_unsolved
         COMMAND ${_case} --nonzero --stderr-contains "--map energy: not available"
                 --absent ${_unwritten_png}
                 -- ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                    ${_gui} ${_session} --map energy --screenshot ${_unwritten_png} --size 320x240)
set_tests_properties(gui.map.energy_unsolved PROPERTIES
  TIMEOUT 120 RESOURCE_LOCK xvfb ENVIRONMENT "QT_QPA_PLATFORM=xcb")
add_test(NAME gui.usage.energy_without_term
         COMMAND ${_case} --exit-code 2 --stderr-one-line --stderr-contains "energy:TERM"
                 -- ${_gui} ${_session} --map energy:)
set_tests_properties(gui.usage.energy_without_term PROPERTIES
  TIMEOUT 60 ENVIRONMENT_MODIFICATION "DISPLAY=unset:;QT_QPA_PLATFORM=unset:")
set_tests_properties(gui.screenshot.session PROPERTIES
  FIXTURES_REQUIRED gui_session_clean FIXTURES_SETUP gui_session_png
  TIMEOUT 120 RESOURCE_LOCK xvfb ENVIRONMENT "QT_QPA_PLATFORM=xcb")
set_tests_properties(gui.bad_session.missing_design PROPERTIES
  TIMEOUT 60 ENVIRONMENT_MODIFICATION "DISPLAY=unset:;QT_QPA_PLATFORM=unset:")

# The constraint tools and weight painting on bunny00 (gui_tools_test.cc): simulated clicks
# and drags, a small solve, and a screenshot of each state, checked afterwards.
set(_tools_shots ${CMAKE_CURRENT_BINARY_DIR}/tools_shots)
file(MAKE_DIRECTORY ${_tools_shots})
set(_tools_pngs tools_curve_drawn.png tools_curve_solved.png tools_painted.png)
add_executable(gui_tools_test gui_tools_test.cc gui_test_main.cc)
target_link_libraries(gui_tools_test PRIVATE formwork_gui_core Qt5::Test GTest::gtest)
target_include_directories(gui_tools_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(gui_tools_test PRIVATE
  FORMWORK_TEST_MESH_DIR="${FORMWORK_MESH_DIR}"
  FORMWORK_PLUGIN_BUILD_DIR="${FORMWORK_PLUGIN_BUILD_DIR}"
  FORMWORK_GUI_TOOLS_SHOT_DIR="${_tools_shots}")
set_target_properties(gui_tools_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
vtk_module_autoinit(TARGETS gui_tools_test MODULES ${_vtk_modules})
add_test(NAME gui.tools.clean COMMAND ${CMAKE_COMMAND} -E rm -f ${_tools_pngs} WORKING_DIRECTORY ${_tools_shots})
add_test(NAME gui.tools
         COMMAND ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                 $<TARGET_FILE:gui_tools_test> --gtest_color=no)
set_tests_properties(gui.tools.clean PROPERTIES FIXTURES_SETUP gui_tools_clean)
set_tests_properties(gui.tools PROPERTIES
  FIXTURES_REQUIRED gui_tools_clean FIXTURES_SETUP gui_tools_png
  TIMEOUT 600 RESOURCE_LOCK xvfb
  ENVIRONMENT "QT_QPA_PLATFORM=xcb;FORMWORK_PLUGIN_PATH=")
foreach(_png IN LISTS _tools_pngs)
  add_test(NAME gui.tools.check.${_png}
           COMMAND ${_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_screenshot.py ${_tools_shots}/${_png}
                   --size 640x480 --min-colours 100 --min-mesh-fraction 0.05)
  set_tests_properties(gui.tools.check.${_png} PROPERTIES FIXTURES_REQUIRED gui_tools_png TIMEOUT 60)
endforeach()

# The workbench backbone on bunny00 (gui_workbench_test.cc): document and undo, sessions,
# recent files and settings, shading and reflection lines, curvature maps with legend, range
# and histogram; a screenshot of each state, checked afterwards. Settings go to a temporary
# folder the test makes, never the user's.
set(_workbench_shots ${CMAKE_CURRENT_BINARY_DIR}/workbench_shots)
file(MAKE_DIRECTORY ${_workbench_shots})
set(_workbench_pngs workbench_kappa1.png workbench_smooth.png workbench_flat.png
                    workbench_wireframe.png workbench_reflection.png)
add_executable(gui_workbench_test gui_workbench_test.cc gui_test_main.cc)
target_link_libraries(gui_workbench_test PRIVATE formwork_gui_core Qt5::Test GTest::gtest)
target_compile_definitions(gui_workbench_test PRIVATE
  FORMWORK_TEST_MESH_DIR="${FORMWORK_MESH_DIR}"
  FORMWORK_GUI_WORKBENCH_SHOT_DIR="${_workbench_shots}")
set_target_properties(gui_workbench_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
vtk_module_autoinit(TARGETS gui_workbench_test MODULES ${_vtk_modules})
add_test(NAME gui.workbench.clean COMMAND ${CMAKE_COMMAND} -E rm -f ${_workbench_pngs}
         WORKING_DIRECTORY ${_workbench_shots})
add_test(NAME gui.workbench
         COMMAND ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                 $<TARGET_FILE:gui_workbench_test> --gtest_color=no)
set_tests_properties(gui.workbench.clean PROPERTIES FIXTURES_SETUP gui_workbench_clean)
set_tests_properties(gui.workbench PROPERTIES
  FIXTURES_REQUIRED gui_workbench_clean FIXTURES_SETUP gui_workbench_png
  TIMEOUT 300 RESOURCE_LOCK xvfb ENVIRONMENT "QT_QPA_PLATFORM=xcb")
foreach(_png IN LISTS _workbench_pngs)
  add_test(NAME gui.workbench.check.${_png}
           COMMAND ${_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_screenshot.py ${_workbench_shots}/${_png}
                   --size 640x480 --min-colours 100 --min-mesh-fraction 0.05)
  set_tests_properties(gui.workbench.check.${_png} PROPERTIES
    FIXTURES_REQUIRED gui_workbench_png TIMEOUT 60)
endforeach()

# The energy-per-face map of a solved session (gui_maps_test.cc), with its screenshot checked.
set(_maps_shots ${CMAKE_CURRENT_BINARY_DIR}/maps_shots)
file(MAKE_DIRECTORY ${_maps_shots})
add_executable(gui_maps_test gui_maps_test.cc gui_test_main.cc)
target_link_libraries(gui_maps_test PRIVATE formwork_gui_core Qt5::Test GTest::gtest)
target_compile_definitions(gui_maps_test PRIVATE FORMWORK_GUI_MAPS_SHOT_DIR="${_maps_shots}")
set_target_properties(gui_maps_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
vtk_module_autoinit(TARGETS gui_maps_test MODULES ${_vtk_modules})
add_dependencies(gui_maps_test energy_conformal energy_areal energy_position energy_area)
add_test(NAME gui.maps.clean COMMAND ${CMAKE_COMMAND} -E rm -f maps_energy.png WORKING_DIRECTORY ${_maps_shots})
add_test(NAME gui.maps
         COMMAND ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                 $<TARGET_FILE:gui_maps_test> --gtest_color=no)
add_test(NAME gui.maps.check.maps_energy.png
         COMMAND ${_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_screenshot.py ${_maps_shots}/maps_energy.png
                 --size 640x480 --min-colours 50 --min-mesh-fraction 0.05)
set_tests_properties(gui.maps.clean PROPERTIES FIXTURES_SETUP gui_maps_clean)
set_tests_properties(gui.maps PROPERTIES FIXTURES_REQUIRED gui_maps_clean FIXTURES_SETUP gui_maps_png
  TIMEOUT 300 RESOURCE_LOCK xvfb ENVIRONMENT "QT_QPA_PLATFORM=xcb")
set_tests_properties(gui.maps.check.maps_energy.png PROPERTIES FIXTURES_REQUIRED gui_maps_png TIMEOUT 60)

# The CI screenshot with a map: kappa1 and its legend on bunny00 from the command line.
set(_map_png ${CMAKE_CURRENT_BINARY_DIR}/bunny00_kappa1.png)
add_test(NAME gui.screenshot.map.clean COMMAND ${CMAKE_COMMAND} -E rm -f ${_map_png})
add_test(NAME gui.screenshot.map
         COMMAND ${FORMWORK_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                 ${_gui} ${FORMWORK_MESH_DIR}/bunny00.off --map kappa1
                 --screenshot ${_map_png} --size 800x600)
add_test(NAME gui.screenshot.map.check
         COMMAND ${_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_screenshot.py ${_map_png}
                 --size 800x600 --min-colours 200 --min-mesh-fraction 0.05)
add_test(NAME gui.usage.bad_map
         COMMAND ${_case} --exit-code 2 --stderr-one-line --stderr-contains=--map
                 -- ${_gui} ${FORMWORK_MESH_DIR}/bunny00.off --map curl)
set_tests_properties(gui.screenshot.map.clean PROPERTIES FIXTURES_SETUP gui_map_clean)
set_tests_properties(gui.screenshot.map PROPERTIES
  FIXTURES_REQUIRED gui_map_clean FIXTURES_SETUP gui_map_png
  TIMEOUT 120 RESOURCE_LOCK xvfb ENVIRONMENT "QT_QPA_PLATFORM=xcb")
set_tests_properties(gui.screenshot.map.check PROPERTIES FIXTURES_REQUIRED gui_map_png TIMEOUT 60)
set_tests_properties(gui.usage.bad_map PROPERTIES
  TIMEOUT 60 ENVIRONMENT_MODIFICATION "DISPLAY=unset:;QT_QPA_PLATFORM=unset:")
