# SPDX-License-Identifier: MIT
# The installed CMake package: `cmake --install <build> --prefix P` writes
# P/lib/cmake/Formwork/{FormworkConfig,FormworkConfigVersion,FormworkTargets,FormworkPlugin}.cmake
# so that an outside project does find_package(Formwork CONFIG REQUIRED) (CMAKE_PREFIX_PATH=P)
# and formwork_add_plugin(...). Included after engine/ so its targets exist.
include(CMakePackageConfigHelpers)

set(FORMWORK_PACKAGE_INSTALL_DIR lib/cmake/Formwork)

# Plugins built outside must carry the same ABI version as the engine: read it from the header
# the config's users compile against, so the two cannot disagree.
file(STRINGS ${PROJECT_SOURCE_DIR}/engine/include/formwork/plugin_api.h _abi_line
     REGEX "^#define FORMWORK_PLUGIN_ABI_VERSION ")
string(REGEX REPLACE "^#define FORMWORK_PLUGIN_ABI_VERSION ([0-9]+)u?.*$" "\\1"
       FORMWORK_PLUGIN_ABI_VERSION "${_abi_line}")

get_target_property(_ceres_header_links formwork_ceres_headers INTERFACE_LINK_LIBRARIES)
if(_ceres_header_links MATCHES "glog::glog")
  set(FORMWORK_PACKAGE_NEEDS_GLOG TRUE)
else()
  set(FORMWORK_PACKAGE_NEEDS_GLOG FALSE)
endif()

set_target_properties(formwork_engine PROPERTIES EXPORT_NAME engine)
set_target_properties(formwork_ceres_headers PROPERTIES EXPORT_NAME ceres_headers)
install(TARGETS formwork_engine formwork_ceres_headers EXPORT FormworkTargets
        LIBRARY DESTINATION lib
        INCLUDES DESTINATION include)
install(EXPORT FormworkTargets NAMESPACE Formwork:: DESTINATION ${FORMWORK_PACKAGE_INSTALL_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/FormworkConfig.cmake.in
  ${PROJECT_BINARY_DIR}/package/FormworkConfig.cmake
  INSTALL_DESTINATION ${FORMWORK_PACKAGE_INSTALL_DIR})
# The engine version is also checked exactly by the plugin loader; SameMinorVersion is the
# promise for CMake (0.1.x plugins keep building), not for binary compatibility.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/FormworkConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/FormworkConfig.cmake
              ${PROJECT_BINARY_DIR}/package/FormworkConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FormworkPlugin.cmake
        DESTINATION ${FORMWORK_PACKAGE_INSTALL_DIR})

# The out-of-tree example plugins, for users to copy (each folder builds on its own against
# this package): <prefix>/share/formwork/plugin_examples/<kind>_<name>/.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/plugin_examples DESTINATION share/formwork)
