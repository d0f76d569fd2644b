# The Python package: isubd/ (pure Python) and its compiled core _isubd (pybind11), put
# together in the build tree at <build>/python/isubd so that
# PYTHONPATH=<build>/python /usr/bin/python3 -c "import isubd" works; docs/python.md.
# Built for Debian's /usr/bin/python3 (the interpreter Debian's Blender embeds) unless
# PYTHON_EXECUTABLE says otherwise.
if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the package is built for")
endif()
find_package(pybind11 2.6 CONFIG REQUIRED)

set(ISUBD_PYTHON_DIR "${CMAKE_BINARY_DIR}/python/isubd")
# NO_EXTRAS: no link-time optimisation (minutes of serial LTO for no measured gain here).
pybind11_add_module(isubd_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(isubd_python PROPERTIES OUTPUT_NAME _isubd
                                              LIBRARY_OUTPUT_DIRECTORY "${ISUBD_PYTHON_DIR}")
target_link_libraries(isubd_python PRIVATE isubd isubd_tools OpenMP::OpenMP_CXX)
isubd_set_warnings(isubd_python)

# The pure-Python files, copied next to the module whenever they change.
file(GLOB ISUBD_PYTHON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/isubd/*.py")
set(ISUBD_PYTHON_SOURCES ${ISUBD_PYTHON_SOURCES} PARENT_SCOPE) # the Blender add-on bundles them
set(copied)
foreach(source ${ISUBD_PYTHON_SOURCES})
    get_filename_component(name "${source}" NAME)
    add_custom_command(OUTPUT "${ISUBD_PYTHON_DIR}/${name}"
                       COMMAND ${CMAKE_COMMAND} -E copy "${source}" "${ISUBD_PYTHON_DIR}/${name}"
                       DEPENDS "${source}")
    list(APPEND copied "${ISUBD_PYTHON_DIR}/${name}")
endforeach()
# The dependency-free stencil-file reader, a module of its own beside the package.
add_custom_command(OUTPUT "${CMAKE_BINARY_DIR}/python/isubd_stencils.py"
                   COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_SOURCE_DIR}/isubd_stencils.py"
                           "${CMAKE_BINARY_DIR}/python/isubd_stencils.py"
                   DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/isubd_stencils.py")
list(APPEND copied "${CMAKE_BINARY_DIR}/python/isubd_stencils.py")
add_custom_target(isubd_python_files ALL DEPENDS ${copied})
add_dependencies(isubd_python isubd_python_files)

# cmake --install: where that Python finds packages under the install prefix, relative to
# it (so that --prefix moves it too). Debian's Python searches lib/python3.X/dist-packages
# (its default scheme would add a second "local" to the prefix); others site-packages.
if(NOT ISUBD_PYTHON_INSTALL_DIR)
    execute_process(
        COMMAND "${PYTHON_EXECUTABLE}" -c
                "import sys, sysconfig; p = sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '/', 'base': '/'}).lstrip('/'); print(p.replace('site-packages', 'dist-packages') if any(x.endswith('dist-packages') for x in sys.path) else p)"
        OUTPUT_VARIABLE ISUBD_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
install(TARGETS isubd_python LIBRARY DESTINATION "${ISUBD_PYTHON_INSTALL_DIR}/isubd")
install(FILES ${ISUBD_PYTHON_SOURCES} DESTINATION "${ISUBD_PYTHON_INSTALL_DIR}/isubd")
install(FILES isubd_stencils.py DESTINATION "${ISUBD_PYTHON_INSTALL_DIR}")

if(ISUBD_BUILD_TESTS)
    add_test(NAME Python.pytest
             COMMAND "${PYTHON_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                     "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    # The apply benchmark on small sizes: keeps it working, asserts nothing about time.
    add_test(NAME Python.ApplyBenchSmoke
             COMMAND "${PYTHON_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/bench/python_apply_bench.py"
                     --smoke)
    set_tests_properties(Python.ApplyBenchSmoke PROPERTIES
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMP_NUM_THREADS=2")
    if(NOT ISUBD_SANITIZE)
        add_test(NAME Python.InstalledPackageImports
                 COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                         -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-work
                         -DPYTHON=${PYTHON_EXECUTABLE} -DPACKAGE_DIR=${ISUBD_PYTHON_INSTALL_DIR}
                         -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/installed.cmake)
        set_tests_properties(Python.InstalledPackageImports PROPERTIES TIMEOUT 120)
    endif()
    set_tests_properties(Python.pytest PROPERTIES
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;ISUBD_CLI=$<TARGET_FILE:isubd_cli>;ISUBD_ASSETS=${PROJECT_SOURCE_DIR}/assets;OMP_NUM_THREADS=2")
endif()
