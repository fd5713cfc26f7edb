# SPDX-License-Identifier: MIT
# panel.cone, built outside Formwork's source tree against an installed Formwork:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<Formwork prefix> && cmake --build build
#   FORMWORK_PLUGIN_PATH=$PWD/build/plugins formwork plugins
# (or `cmake --install build --prefix <Formwork prefix>`: the engine then finds it by itself).
cmake_minimum_required(VERSION 3.25)
project(formwork_panel_cone LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)  # Eigen is slow unoptimized
endif()

# Formwork::engine with its dependencies, and formwork_add_plugin.
find_package(Formwork 0.1 CONFIG REQUIRED)

# The module: <build>/plugins/panel_cone.so.
formwork_add_plugin(panel_cone SOURCES panel_cone.cc)
