# SPDX-License-Identifier: MIT
# formwork_engine: the shared library with everything but the GUI (no Qt here).
configure_file(include/formwork/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/formwork/version.h
               @ONLY)

file(GLOB FORMWORK_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(formwork_engine SHARED ${FORMWORK_ENGINE_SOURCES})
add_library(Formwork::engine ALIAS formwork_engine)
target_include_directories(formwork_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# Debian's libceres.a is compiled with -fvisibility=hidden: its symbols become local in the
# engine and cannot be re-exported, so plugins and tests could not resolve them (dlopen fails
# with "undefined symbol: _ZTIN5ceres12CostFunctionE"). Link the shared libceres.so.3 of the
# same Debian build instead: one copy of Ceres in the process, visible to everyone.
find_library(FORMWORK_CERES_SHARED_LIBRARY NAMES libceres.so.3 ceres REQUIRED)
# Debian's libceres.so.3 also depends on ATLAS's libf77blas.so.3, whose dgemm_/dsyrk_/dtrsm_
# then win the symbol lookup over OpenBLAS's, and CHOLMOD's supernodal factorization runs in
# serial ATLAS. OpenBLAS as the engine's first dependency comes earlier in the breadth-first
# lookup order of every program that links the engine, so its BLAS is the one used. Kept even
# though the engine calls no BLAS itself (--no-as-needed).
find_library(FORMWORK_OPENBLAS_LIBRARY NAMES libopenblas.so.0 openblas)
if(FORMWORK_OPENBLAS_LIBRARY)
  target_link_libraries(formwork_engine PUBLIC
    "-Wl,--push-state,--no-as-needed" ${FORMWORK_OPENBLAS_LIBRARY} "-Wl,--pop-state")
endif()
target_link_libraries(formwork_engine
  PUBLIC Eigen3::Eigen OpenMeshCore OpenMeshTools nlohmann_json::nlohmann_json
         formwork_ceres_headers ${FORMWORK_CERES_SHARED_LIBRARY} spdlog::spdlog fmt::fmt
  PRIVATE formwork_cholmod formwork_flann TBB::tbb PkgConfig::STB PNG::PNG CGAL::CGAL formwork_opensubdiv
          ${CMAKE_DL_LIBS})
target_compile_definitions(formwork_engine PUBLIC _USE_MATH_DEFINES)
# Shipped data files (resources/cost_sets, read by paneling_design.cc): found through
# FORMWORK_RESOURCE_DIR, then <engine library>/../share/formwork (installed), then the source
# tree (build tree). Set on the one source file, so changing it recompiles only that file.
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/paneling_design.cc APPEND PROPERTY
  COMPILE_DEFINITIONS FORMWORK_SOURCE_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources")
target_compile_options(formwork_engine PRIVATE -Wall -Wextra)
set_target_properties(formwork_engine PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  INSTALL_RPATH "$ORIGIN")

# The library itself is installed with its export set in cmake/FormworkPackage.cmake.
install(DIRECTORY include/formwork DESTINATION include FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/formwork/version.h DESTINATION include/formwork)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/cost_sets DESTINATION share/formwork)
