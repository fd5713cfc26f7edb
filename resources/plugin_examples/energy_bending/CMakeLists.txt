# SPDX-License-Identifier: MIT
# An energy block built outside Formwork's source tree, against the installed package:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<Formwork prefix> && cmake --build build
# writes build/plugins/energy_bending.so; FORMWORK_PLUGIN_PATH=build/plugins makes formwork,
# formwork-gui and the Python module load it. `ctest --test-dir build` runs its derivative check.
cmake_minimum_required(VERSION 3.20)
project(formwork_energy_bending LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Formwork CONFIG REQUIRED)

formwork_add_plugin(energy_bending SOURCES energy_bending.cc)

# The shipped derivative checker on the built module.
enable_testing()
add_executable(energy_bending_check energy_bending_check.cc)
target_link_libraries(energy_bending_check PRIVATE Formwork::engine)
add_test(NAME energy_bending.derivatives
         COMMAND energy_bending_check $<TARGET_FILE:energy_bending>)
