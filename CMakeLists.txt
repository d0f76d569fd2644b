cmake_minimum_required(VERSION 3.16)
project(isubd VERSION 0.1.0 DESCRIPTION "Interpolatory subdivision as OpenSubdiv stencil tables"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON) # for scripts/lint.sh (clang-tidy)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ISUBD_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ISUBD_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
option(ISUBD_BUILD_VIEWER "Build isubd-viewer (GLFW window, OSMesa headless)" ON)
option(ISUBD_WERROR "Treat warnings in isubd's own code as errors" ON)
option(ISUBD_BUILD_PYTHON "Build the Python package (pybind11; python/)" ON)
option(ISUBD_BUILD_FUZZERS "Build the libFuzzer targets (clang; scripts/fuzz.sh)" OFF)
set(ISUBD_SANITIZE "" CACHE STRING "Sanitizers for the whole build, e.g. address,undefined")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)

find_package(OpenSubdiv 3.4 REQUIRED)
find_package(Boost 1.74 CONFIG REQUIRED) # headers only: Boost.Multiprecision's cpp_int
find_package(OpenMesh CONFIG REQUIRED) # no version file is shipped: no version argument
find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

if(ISUBD_SANITIZE)
    add_compile_options(-fsanitize=${ISUBD_SANITIZE} -fno-omit-frame-pointer
                        -fno-sanitize-recover=all)
    add_link_options(-fsanitize=${ISUBD_SANITIZE})
endif()

# Warnings as errors on our own targets only (third-party headers are included as SYSTEM).
function(isubd_set_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
    # GCC 12 flags memory it cannot see initialised inside inlined third-party code:
    # cpp_int's inline limbs (Boost.Multiprecision) and OpenMesh's PropertyT::push_back,
    # which appends a deliberately uninitialised VectorT. Clang has no such warning.
    target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
    if(ISUBD_WERROR)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
endfunction()

# The scheme catalogue lives in stencils/ at the top level; it is exposed to the compiler
# (and installed) as isubd/stencils/, so that every include names its library.
set(ISUBD_GENERATED_INCLUDE "${CMAKE_CURRENT_BINARY_DIR}/include")
file(MAKE_DIRECTORY "${ISUBD_GENERATED_INCLUDE}/isubd")
file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}/stencils"
     "${ISUBD_GENERATED_INCLUDE}/isubd/stencils" SYMBOLIC)

# The library is a stack of layers (docs/architecture.md), one static library each, each
# linked only to the layers below it; src/isubd/<layer>/ holds a layer's files, and the
# scheme catalogue in stencils/ is the stencils layer. tests/layersTest.py checks that no
# file includes a higher layer.
function(isubd_add_layer layer)
    cmake_parse_arguments(ARG "" "DIR" "PUBLIC;PRIVATE" ${ARGN})
    if(NOT ARG_DIR)
        set(ARG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/src/isubd/${layer}")
    endif()
    file(GLOB sources CONFIGURE_DEPENDS "${ARG_DIR}/*.cpp")
    add_library(isubd_${layer} STATIC ${sources})
    add_library(isubd::${layer} ALIAS isubd_${layer})
    set_target_properties(isubd_${layer} PROPERTIES EXPORT_NAME ${layer}
                                                    POSITION_INDEPENDENT_CODE ON)
    target_include_directories(isubd_${layer} PUBLIC
        "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>"
        "$<BUILD_INTERFACE:${ISUBD_GENERATED_INCLUDE}>"
        "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
    target_link_libraries(isubd_${layer} PUBLIC ${ARG_PUBLIC}
                                         PRIVATE OpenMP::OpenMP_CXX ${ARG_PRIVATE})
    isubd_set_warnings(isubd_${layer})
endfunction()

# Header-only dependencies that no installed header includes (Eigen) are build-time only, so
# that the installed package need not find them; Boost's headers are mask's interface, and
# isubdConfig.cmake adds them to isubd::mask when a component that includes them is asked for.
isubd_add_layer(mask PUBLIC $<BUILD_INTERFACE:Boost::headers>)
isubd_add_layer(topology)
isubd_add_layer(stencils DIR "${CMAKE_CURRENT_SOURCE_DIR}/stencils" PUBLIC isubd_mask isubd_topology
                PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>)
isubd_add_layer(far PUBLIC isubd_stencils OpenSubdiv::osdCPU)
isubd_add_layer(osd PUBLIC isubd_far)
isubd_add_layer(io PUBLIC isubd_far PRIVATE OpenMeshCore)
isubd_add_layer(analysis PUBLIC isubd_far PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>)
# The tools layer (option parsing and scheme names shared by the two front ends) is built
# for them and not installed: its interface is CLI11's.
isubd_add_layer(tools PUBLIC isubd_far isubd_osd isubd_io isubd_analysis CLI11::CLI11
                PRIVATE nlohmann_json::nlohmann_json)

# isubd::isubd: every installed layer.
set(ISUBD_LAYERS isubd_mask isubd_topology isubd_stencils isubd_far isubd_osd isubd_io
                 isubd_analysis)
add_library(isubd INTERFACE)
add_library(isubd::isubd ALIAS isubd)
target_link_libraries(isubd INTERFACE ${ISUBD_LAYERS})

file(GLOB ISUBD_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp")
add_executable(isubd_cli ${ISUBD_CLI_SOURCES})
set_target_properties(isubd_cli PROPERTIES OUTPUT_NAME isubd)
target_link_libraries(isubd_cli PRIVATE isubd isubd_tools nlohmann_json::nlohmann_json)
target_compile_definitions(isubd_cli PRIVATE ISUBD_VERSION="${PROJECT_VERSION}")
isubd_set_warnings(isubd_cli)

# Installation: a CMake package, find_package(isubd) -> isubd::isubd.
install(TARGETS isubd ${ISUBD_LAYERS} EXPORT isubdTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS isubd_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The public headers, listed (cmake/publicHeaders.cmake): what is not listed is internal.
include(cmake/publicHeaders.cmake)
foreach(header ${ISUBD_PUBLIC_HEADERS})
    get_filename_component(dir "${header}" DIRECTORY)
    if(header MATCHES "^stencils/")
        set(source "${CMAKE_CURRENT_SOURCE_DIR}/${header}")
    else()
        set(source "${CMAKE_CURRENT_SOURCE_DIR}/src/isubd/${header}")
    endif()
    install(FILES "${source}" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isubd/${dir})
endforeach()
set(ISUBD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/isubd)
install(EXPORT isubdTargets NAMESPACE isubd:: DESTINATION ${ISUBD_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/isubdConfig.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/isubdConfig.cmake" INSTALL_DESTINATION ${ISUBD_CMAKE_DIR})
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/isubdConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/isubdConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/isubdConfigVersion.cmake"
              cmake/FindOpenSubdiv.cmake
        DESTINATION ${ISUBD_CMAKE_DIR})

if(ISUBD_BUILD_VIEWER)
    add_subdirectory(viewer)
endif()
if(ISUBD_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(ISUBD_BUILD_BENCHMARKS)
    add_subdirectory(bench)
endif()
if(ISUBD_BUILD_PYTHON)
    add_subdirectory(python)
    add_subdirectory(blender) # the add-on carries the Python package
endif()
