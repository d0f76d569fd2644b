# isubd-viewer: one renderer (renderer.cpp), two ways to get an OpenGL 3.3 core context:
# a GLFW window (window.cpp) and, with no display (offscreen.cpp), OSMesa or EGL on Mesa's
# surfaceless platform. Osd's GL evaluators (gpuEvaluation.cpp) run under EGL only.
enable_language(C)
find_package(glfw3 3.3 CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
if(NOT TARGET OpenSubdiv::osdGPU)
    message(FATAL_ERROR "isubd-viewer needs libosdGPU: apt-get install libosd-dev "
                        "(or configure with -DISUBD_BUILD_VIEWER=OFF)")
endif()

# The GL loader is generated at build time by glad (Debian's python3-glad), from the GL
# registry packaged with it (--reproducible: no network). Debian installs it for the
# system Python, which need not be the first python3 on PATH.
find_program(ISUBD_GLAD_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
execute_process(COMMAND "${ISUBD_GLAD_PYTHON}" -c "import glad"
                RESULT_VARIABLE ISUBD_GLAD_MISSING OUTPUT_QUIET ERROR_QUIET)
if(NOT ISUBD_GLAD_PYTHON OR ISUBD_GLAD_MISSING)
    message(FATAL_ERROR "isubd-viewer needs glad: apt-get install python3-glad "
                        "(or configure with -DISUBD_BUILD_VIEWER=OFF)")
endif()
set(ISUBD_GLAD_DIR "${CMAKE_CURRENT_BINARY_DIR}/glad")
add_custom_command(
    OUTPUT "${ISUBD_GLAD_DIR}/src/gl.c" "${ISUBD_GLAD_DIR}/include/glad/gl.h"
    COMMAND "${ISUBD_GLAD_PYTHON}" -m glad --api gl:core=4.3 --extensions= --quiet
            --reproducible --out-path "${ISUBD_GLAD_DIR}" c
    COMMENT "Generating the OpenGL 4.3 core loader with glad")
add_library(isubd_glad STATIC "${ISUBD_GLAD_DIR}/src/gl.c")
target_include_directories(isubd_glad SYSTEM PUBLIC "${ISUBD_GLAD_DIR}/include")
target_link_libraries(isubd_glad PUBLIC ${CMAKE_DL_LIBS})

# What needs no OpenGL: images, camera, the refined model. Also used by the image tests.
add_library(isubd_viewer_core STATIC image.cpp camera.cpp viewerModel.cpp)
target_include_directories(isubd_viewer_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(isubd_viewer_core PUBLIC isubd isubd_tools PNG::PNG
                                               Eigen3::Eigen)
isubd_set_warnings(isubd_viewer_core)

# The renderer, the headless contexts and Osd's GL evaluators; also used by the GPU tests
# and bench/glEvalBench.cpp. No OpenGL::GL: our GL calls go through glad's pointers (to
# OSMesa, EGL or GLFW's context); libosdGPU dlopens libGL.so.1 itself, at run time.
add_library(isubd_viewer_gl STATIC renderer.cpp offscreen.cpp gpuEvaluation.cpp)
target_link_libraries(isubd_viewer_gl PUBLIC isubd_viewer_core isubd_glad PkgConfig::OSMESA
                                             PkgConfig::EGL OpenSubdiv::osdGPU)
isubd_set_warnings(isubd_viewer_gl)

add_executable(isubd_viewer main.cpp window.cpp)
set_target_properties(isubd_viewer PROPERTIES OUTPUT_NAME isubd-viewer)
target_link_libraries(isubd_viewer PRIVATE isubd_viewer_gl glfw)
isubd_set_warnings(isubd_viewer)
install(TARGETS isubd_viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
