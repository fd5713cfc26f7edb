# SPDX-License-Identifier: MIT
# Formwork: constraint-based surface processing (engine, plugins, CLI, Python module, GUI).
cmake_minimum_required(VERSION 3.25)
project(Formwork VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # CGAL and Eigen are unusably slow without optimization.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FORMWORK_BUILD_GUI "Build formwork-gui (Qt5 + VTK)" ON)
option(FORMWORK_BUILD_PYTHON "Build the Python module" ON)
option(FORMWORK_BUILD_TESTS "Build the tests" ON)
option(FORMWORK_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(FORMWORK_USE_JEMALLOC "Link the formwork command-line tool with jemalloc (libjemalloc-dev)" ON)

# Everything runs from the build tree: binaries in bin/, plugins in one folder.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(FORMWORK_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/lib/formwork/plugins)
set(FORMWORK_PLUGIN_INSTALL_SUBDIR lib/formwork/plugins)
set(FORMWORK_DATA_DIR ${PROJECT_BINARY_DIR}/data)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(FormworkDependencies)
include(FormworkPlugin)
include(FormworkData)

if(FORMWORK_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(engine)
# The installed CMake package (Formwork::engine, formwork_add_plugin) for outside plugins.
include(FormworkPackage)
add_subdirectory(plugins)
# The VTK plot library comes before the CLI, which links it when it exists.
if(FORMWORK_BUILD_GUI)
  add_subdirectory(render)
endif()
add_subdirectory(cli)
if(FORMWORK_BUILD_PYTHON)
  add_subdirectory(scripting)
endif()
if(FORMWORK_BUILD_GUI)
  add_subdirectory(gui)
endif()
if(FORMWORK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FORMWORK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
