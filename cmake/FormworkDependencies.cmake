# SPDX-License-Identifier: MIT
# All find_package calls, in the order that works with Debian 12's packages.
# Python first: left alone, CMake may pick up a pyenv shim instead of Debian's python3.11.
if(FORMWORK_BUILD_PYTHON OR FORMWORK_BUILD_GUI)
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3.11)
    set(Python_EXECUTABLE /usr/bin/python3.11)
  endif()
  find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module Development.Embed)
  find_package(pybind11 2.10 CONFIG REQUIRED)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED CONFIG)
find_package(Ceres 2.1 REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)

# CHOLMOD has no CMake config: wrap it in our own target (not SuiteSparse::*, which Ceres'
# finder overwrites).
find_path(FORMWORK_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(FORMWORK_CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(FORMWORK_SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(formwork_cholmod INTERFACE)
target_include_directories(formwork_cholmod SYSTEM INTERFACE ${FORMWORK_CHOLMOD_INCLUDE_DIR})
target_link_libraries(formwork_cholmod INTERFACE ${FORMWORK_CHOLMOD_LIBRARY}
                      ${FORMWORK_SUITESPARSECONFIG_LIBRARY})

# Ceres' headers for plugins and tests. The engine links Debian's shared libceres (see
# engine/CMakeLists.txt): the static libceres.a is built with hidden visibility, so plugins could
# not resolve its symbols through the engine.
add_library(formwork_ceres_headers INTERFACE)
get_target_property(_ceres_includes Ceres::ceres INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(formwork_ceres_headers SYSTEM INTERFACE ${_ceres_includes})
find_package(glog CONFIG QUIET)
if(TARGET glog::glog)
  target_link_libraries(formwork_ceres_headers INTERFACE glog::glog)
endif()

if(FORMWORK_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(FORMWORK_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
endif()

# FLANN 1.9 is header-only; its .pc file drags in HDF5 and MPI, so only its headers are found
# and LZ4 (which its serialization headers include) is linked through pkg-config.
find_path(FORMWORK_FLANN_INCLUDE_DIR flann/flann.hpp REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
add_library(formwork_flann INTERFACE)
target_include_directories(formwork_flann SYSTEM INTERFACE ${FORMWORK_FLANN_INCLUDE_DIR})
target_link_libraries(formwork_flann INTERFACE PkgConfig::LZ4)

# stb's image reader and writer (PNG, JPEG): Debian ships the implementations compiled in
# libstb.so, found through its .pc file.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# libpng writes the PNGs (engine/src/png_encoder.cc): about 4x faster than stb's encoder.
find_package(PNG REQUIRED)

# jemalloc, linked into the command-line tool only (FORMWORK_USE_JEMALLOC): a process-wide
# allocator belongs to the executable, never to the engine library a host program loads.
if(FORMWORK_USE_JEMALLOC)
  pkg_check_modules(JEMALLOC REQUIRED IMPORTED_TARGET jemalloc)
endif()

# OpenSubdiv 3.5 (limit surfaces of subdivision cages, engine/src/subdivision_surface.cc only):
# Debian's CMake config names a static libosdCPU.a that the package does not ship, so the header
# folder and the shared libosdCPU are found directly.
find_path(FORMWORK_OPENSUBDIV_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
find_library(FORMWORK_OSDCPU_LIBRARY NAMES osdCPU REQUIRED)
add_library(formwork_opensubdiv SHARED IMPORTED)
set_target_properties(formwork_opensubdiv PROPERTIES
  IMPORTED_LOCATION ${FORMWORK_OSDCPU_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${FORMWORK_OPENSUBDIV_INCLUDE_DIR})

# CGAL last: its finder prepends its own find-modules to CMAKE_MODULE_PATH, which breaks plain
# find_package calls made after it. Header-only; used only inside engine/src/image_mesh.cc (its
# translation units are slow and large to compile).
find_package(CGAL 5.5 REQUIRED)
