# SPDX-License-Identifier: MIT
# Real test meshes come from Debian's libcgal-demo (installed by scripts/setup.sh); they are
# extracted into the build tree at configure time, never committed.
set(FORMWORK_CGAL_DATA_ARCHIVE /usr/share/doc/libcgal-dev/data.tar.gz CACHE FILEPATH
    "CGAL demo data archive (Debian package libcgal-demo)")
set(FORMWORK_MESH_DIR ${FORMWORK_DATA_DIR}/meshes)
if(EXISTS ${FORMWORK_CGAL_DATA_ARCHIVE})
  if(NOT EXISTS ${FORMWORK_MESH_DIR}/bunny00.off)
    message(STATUS "Formwork: extracting meshes from ${FORMWORK_CGAL_DATA_ARCHIVE}")
    file(MAKE_DIRECTORY ${FORMWORK_DATA_DIR}/cgal)
    file(ARCHIVE_EXTRACT INPUT ${FORMWORK_CGAL_DATA_ARCHIVE}
         DESTINATION ${FORMWORK_DATA_DIR}/cgal PATTERNS "*data/meshes/*.off")
    file(GLOB_RECURSE _offs ${FORMWORK_DATA_DIR}/cgal/*.off)
    file(MAKE_DIRECTORY ${FORMWORK_MESH_DIR})
    foreach(_off IN LISTS _offs)
      get_filename_component(_name ${_off} NAME)
      file(COPY_FILE ${_off} ${FORMWORK_MESH_DIR}/${_name} ONLY_IF_DIFFERENT)
    endforeach()
  endif()
  set(FORMWORK_HAVE_MESHES ON)
else()
  message(WARNING "Formwork: ${FORMWORK_CGAL_DATA_ARCHIVE} not found (run scripts/setup.sh); "
                  "tests on real meshes are skipped")
  set(FORMWORK_HAVE_MESHES OFF)
endif()
