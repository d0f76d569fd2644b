# FindOpenSubdiv
# --------------
# Debian's OpenSubdiv package ships an exported CMake config that names static libraries
# (libosdCPU.a, libosdGPU.a) the package does not install, so find_package(OpenSubdiv CONFIG)
# aborts configure. This module finds the shared libraries directly.
#
# Defines OpenSubdiv_FOUND, OpenSubdiv_VERSION, OpenSubdiv_INCLUDE_DIR and the imported
# targets OpenSubdiv::osdCPU (Far, Sdc, Vtr, Osd CPU evaluators) and OpenSubdiv::osdGPU.

find_path(OpenSubdiv_INCLUDE_DIR NAMES opensubdiv/version.h)
find_library(OpenSubdiv_osdCPU_LIBRARY NAMES osdCPU)
find_library(OpenSubdiv_osdGPU_LIBRARY NAMES osdGPU)

if(OpenSubdiv_INCLUDE_DIR AND EXISTS "${OpenSubdiv_INCLUDE_DIR}/opensubdiv/version.h")
    file(STRINGS "${OpenSubdiv_INCLUDE_DIR}/opensubdiv/version.h" _osd_version_lines
         REGEX "#define OPENSUBDIV_VERSION_(MAJOR|MINOR|PATCH) ")
    foreach(_part MAJOR MINOR PATCH)
        string(REGEX REPLACE ".*#define OPENSUBDIV_VERSION_${_part} ([0-9]+).*" "\\1"
               _osd_${_part} "${_osd_version_lines}")
    endforeach()
    set(OpenSubdiv_VERSION "${_osd_MAJOR}.${_osd_MINOR}.${_osd_PATCH}")
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenSubdiv
    REQUIRED_VARS OpenSubdiv_osdCPU_LIBRARY OpenSubdiv_INCLUDE_DIR
    VERSION_VAR OpenSubdiv_VERSION)

if(OpenSubdiv_FOUND AND NOT TARGET OpenSubdiv::osdCPU)
    add_library(OpenSubdiv::osdCPU UNKNOWN IMPORTED)
    set_target_properties(OpenSubdiv::osdCPU PROPERTIES
        IMPORTED_LOCATION "${OpenSubdiv_osdCPU_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${OpenSubdiv_INCLUDE_DIR}")
    if(OpenSubdiv_osdGPU_LIBRARY)
        add_library(OpenSubdiv::osdGPU UNKNOWN IMPORTED)
        set_target_properties(OpenSubdiv::osdGPU PROPERTIES
            IMPORTED_LOCATION "${OpenSubdiv_osdGPU_LIBRARY}"
            INTERFACE_INCLUDE_DIRECTORIES "${OpenSubdiv_INCLUDE_DIR}"
            INTERFACE_LINK_LIBRARIES "OpenSubdiv::osdCPU;${CMAKE_DL_LIBS}")
    endif()
endif()
mark_as_advanced(OpenSubdiv_INCLUDE_DIR OpenSubdiv_osdCPU_LIBRARY OpenSubdiv_osdGPU_LIBRARY)
