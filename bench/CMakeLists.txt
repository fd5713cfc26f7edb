# SPDX-License-Identifier: MIT
# Benchmarks (not tests): Google Benchmark executables whose numbers BENCHMARKS.md quotes.
file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(_src IN LISTS _bench_sources)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE formwork_engine benchmark::benchmark)
  target_compile_definitions(${_name} PRIVATE FORMWORK_BENCH_MESH_DIR="${FORMWORK_MESH_DIR}")
endforeach()
