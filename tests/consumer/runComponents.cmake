# Builds tests/consumer/renderer-only against the installed package with only the far and
# osd components and with OpenMesh, Boost and Eigen made unfindable, runs it, and checks
# with ldd that the program loads no multiprecision library and no OpenMesh; then that an
# unknown component fails find_package.
# Arguments: ISUBD_BUILD_DIR, WORK_DIR.
set(PROJECT_DIR "${CMAKE_CURRENT_LIST_DIR}/renderer-only")
set(CONFIGURE_ARGS -DCMAKE_DISABLE_FIND_PACKAGE_OpenMesh=ON -DCMAKE_DISABLE_FIND_PACKAGE_Boost=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON)
include("${CMAKE_CURRENT_LIST_DIR}/installAndBuild.cmake")
set(program "${WORK_DIR}/build/rendererOnly")
run("${program}")
execute_process(COMMAND ldd "${program}" OUTPUT_VARIABLE libraries RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ldd ${program} failed")
endif()
string(REGEX MATCHALL "(libgmp|libboost|libOpenMesh)[^ \n]*" culprits "${libraries}")
if(culprits)
    message(FATAL_ERROR "${program} loads ${culprits}:\n${libraries}")
endif()
if(NOT libraries MATCHES "libosdCPU")
    message(FATAL_ERROR "ldd shows no libosdCPU: is this the program?\n${libraries}")
endif()
message(STATUS "rendererOnly loads no GMP, Boost or OpenMesh library:\n${libraries}")

# An unknown component fails find_package, naming it and the known ones.
set(unknown "${WORK_DIR}/unknown")
file(WRITE "${unknown}/CMakeLists.txt" "cmake_minimum_required(VERSION 3.16)\n"
     "project(unknown LANGUAGES CXX)\nfind_package(isubd REQUIRED COMPONENTS far nosuch)\n")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${unknown}" -B "${unknown}/build"
                        -DCMAKE_PREFIX_PATH=${prefix}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(rc EQUAL 0 OR NOT out MATCHES "isubd has no component nosuch \\(it has: mask topology")
    message(FATAL_ERROR "find_package(isubd COMPONENTS nosuch) did not fail as it should:\n${out}")
endif()
