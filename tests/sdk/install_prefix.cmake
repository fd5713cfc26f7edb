# SPDX-License-Identifier: MIT
# cmake -DBUILD_DIR=<build> -DPREFIX=<prefix> -P install_prefix.cmake
# A fresh install of the build into PREFIX: the folder is emptied first, so nothing of an older
# install (a removed header, a renamed plugin) survives to make the SDK tests pass by accident.
foreach(_var BUILD_DIR PREFIX)
  if(NOT ${_var})
    message(FATAL_ERROR "install_prefix.cmake: ${_var} is not set")
  endif()
endforeach()
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
                OUTPUT_VARIABLE _out ERROR_VARIABLE _err RESULT_VARIABLE _result)
if(NOT _result EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD_DIR} --prefix ${PREFIX} failed (${_result}):\n${_out}\n${_err}")
endif()
foreach(_file lib/cmake/Formwork/FormworkConfig.cmake lib/cmake/Formwork/FormworkConfigVersion.cmake
              lib/cmake/Formwork/FormworkTargets.cmake lib/cmake/Formwork/FormworkPlugin.cmake
              include/formwork/plugin_api.h include/formwork/version.h bin/formwork)
  if(NOT EXISTS ${PREFIX}/${_file})
    message(FATAL_ERROR "install_prefix.cmake: ${PREFIX}/${_file} was not installed")
  endif()
endforeach()
file(GLOB _plugins ${PREFIX}/lib/formwork/plugins/*.so)
list(LENGTH _plugins _count)
message(STATUS "installed ${BUILD_DIR} into ${PREFIX}: ${_count} plugin modules in lib/formwork/plugins")
