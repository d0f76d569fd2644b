find_package(GTest REQUIRED)
find_program(ISUBD_PYTHON NAMES python3 REQUIRED)
include(GoogleTest)

# Unit tests of the library.
add_executable(isubd_tests
    rationalTest.cpp
    lagrangeMaskTest.cpp
    errataTest.cpp
    curveTest.cpp
    topologyTest.cpp
    lagrangeGridTest.cpp
    kobbeltTest.cpp
    stencilFileTest.cpp
    stencilEvaluatorTest.cpp
    meshReaderTest.cpp
    entryPointsTest.cpp
    oneShotTest.cpp
    nonManifoldTest.cpp
    semiSharpTest.cpp
    faceVaryingTest.cpp
    limitTest.cpp
    limitLocationTest.cpp
    lagrangeFourPointTest.cpp
    polygonSplitTest.cpp)
# OpenMesh directly too: meshReaderTest checks the OpenMesh behaviour the reader guards against.
# (The same GCC 12 warning about OpenMesh's PropertyT::push_back as for src/isubd/io/meshIO.cpp.)
set_source_files_properties(meshReaderTest.cpp PROPERTIES
    COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
target_link_libraries(isubd_tests PRIVATE isubd OpenMeshCore GTest::gtest_main OpenMP::OpenMP_CXX)
target_compile_definitions(isubd_tests PRIVATE ISUBD_ASSETS="${PROJECT_SOURCE_DIR}/assets"
    ISUBD_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    ISUBD_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/mesh")
isubd_set_warnings(isubd_tests)
gtest_discover_tests(isubd_tests DISCOVERY_TIMEOUT 60)

# Thread safety (also built alone under ThreadSanitizer by run_tests.sh).
add_executable(isubd_thread_tests threadSafetyTest.cpp)
target_link_libraries(isubd_thread_tests PRIVATE isubd GTest::gtest_main)
target_compile_definitions(isubd_thread_tests PRIVATE ISUBD_ASSETS="${PROJECT_SOURCE_DIR}/assets")
isubd_set_warnings(isubd_thread_tests)
gtest_discover_tests(isubd_thread_tests DISCOVERY_TIMEOUT 60)

# Tests of the isubd command line: they run the real binary.
add_executable(isubd_cli_tests cliTest.cpp)
target_link_libraries(isubd_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(isubd_cli_tests PRIVATE
    ISUBD_CLI="$<TARGET_FILE:isubd_cli>"
    ISUBD_ASSETS="${PROJECT_SOURCE_DIR}/assets")
add_dependencies(isubd_cli_tests isubd_cli)
isubd_set_warnings(isubd_cli_tests)
gtest_discover_tests(isubd_cli_tests DISCOVERY_TIMEOUT 60)

# The smoothness analysis (library and `isubd analyze`).
add_executable(isubd_analysis_tests analysisTest.cpp analyzeCliTest.cpp)
target_link_libraries(isubd_analysis_tests PRIVATE isubd GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(isubd_analysis_tests PRIVATE ISUBD_CLI="$<TARGET_FILE:isubd_cli>")
add_dependencies(isubd_analysis_tests isubd_cli)
isubd_set_warnings(isubd_analysis_tests)
gtest_discover_tests(isubd_analysis_tests DISCOVERY_TIMEOUT 60)

# The tools layer's name tables.
add_executable(isubd_tools_tests namesTest.cpp)
target_link_libraries(isubd_tools_tests PRIVATE isubd_tools GTest::gtest_main)
isubd_set_warnings(isubd_tools_tests)
gtest_discover_tests(isubd_tools_tests DISCOVERY_TIMEOUT 60)

# A consumer project built against the installed package. Sanitized builds are skipped:
# the consumer is not built with the sanitizer runtime.
if(NOT ISUBD_SANITIZE)
    add_test(NAME InstalledPackage.FindPackageAndBuildConsumer
             COMMAND ${CMAKE_COMMAND}
                 -DISUBD_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
    set_tests_properties(InstalledPackage.FindPackageAndBuildConsumer PROPERTIES TIMEOUT 300)
    # The program a renderer writes (examples/renderer): Far::TopologyDescriptor in, isubd's
    # Kobbelt table evaluated by Osd::CpuEvaluator, checked against the CLI's refinement.
    add_test(NAME InstalledPackage.RendererExample
             COMMAND ${CMAKE_COMMAND}
                 -DISUBD_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DEXAMPLE_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/renderer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/renderer-work
                 -DISUBD_CLI=$<TARGET_FILE:isubd_cli>
                 -DPYTHON=${ISUBD_PYTHON}
                 -DCOMPARE=${CMAKE_CURRENT_SOURCE_DIR}/compareObj.py
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/runRenderer.cmake)
    set_tests_properties(InstalledPackage.RendererExample PROPERTIES TIMEOUT 300)
    # find_package(isubd COMPONENTS far osd) with OpenMesh, Boost and Eigen unfindable, and
    # a program of Kobbelt's and the ternary rules that ldd shows loading none of them.
    add_test(NAME InstalledPackage.RendererComponentsNeedOnlyOpenSubdiv
             COMMAND ${CMAKE_COMMAND}
                 -DISUBD_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/components-work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/runComponents.cmake)
    set_tests_properties(InstalledPackage.RendererComponentsNeedOnlyOpenSubdiv
                         PROPERTIES TIMEOUT 300)
endif()

# The layer stack: no file includes a layer above its own, no layer target links upward.
add_test(NAME Layers.NoFileIncludesAHigherLayer
         COMMAND ${ISUBD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layersTest.py ${PROJECT_SOURCE_DIR})

# The headers a renderer needs pull in neither Boost nor OpenMesh (cmake/publicHeaders.cmake).
add_test(NAME Layers.RendererHeadersNeedNoBoostNorOpenMesh
         COMMAND ${CMAKE_COMMAND}
             -DCXX=${CMAKE_CXX_COMPILER}
             -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
             -DINCLUDE_DIRS=${PROJECT_SOURCE_DIR}/src$<SEMICOLON>${ISUBD_GENERATED_INCLUDE}$<SEMICOLON>${OpenSubdiv_INCLUDE_DIR}
             -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/renderer-headers
             -P ${CMAKE_CURRENT_SOURCE_DIR}/rendererHeadersTest.cmake)

# The example renderers copy: built with nothing but the reader header (C++11), then run
# on a table the tool writes.
add_test(NAME Example.ReaderHeaderAlone
         COMMAND ${CMAKE_COMMAND} -E env CXX=${CMAKE_CXX_COMPILER} ISUBD=$<TARGET_FILE:isubd_cli>
                 sh ${CMAKE_CURRENT_SOURCE_DIR}/example/run.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/example-work)

# Image regression of isubd-viewer: headless renders (OSMesa and EGL) against tests/golden/*.png.
if(ISUBD_BUILD_VIEWER)
    add_executable(isubd_image_compare imageCompare.cpp)
    target_link_libraries(isubd_image_compare PRIVATE isubd_viewer_core)
    isubd_set_warnings(isubd_image_compare)

    add_executable(isubd_viewer_tests viewerTest.cpp)
    target_link_libraries(isubd_viewer_tests PRIVATE isubd_viewer_gl GTest::gtest_main)
    target_compile_definitions(isubd_viewer_tests PRIVATE
        ISUBD_VIEWER="$<TARGET_FILE:isubd_viewer>"
        ISUBD_IMAGE_COMPARE="$<TARGET_FILE:isubd_image_compare>"
        ISUBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        ISUBD_ASSETS="${PROJECT_SOURCE_DIR}/assets")
    add_dependencies(isubd_viewer_tests isubd_viewer isubd_image_compare)
    isubd_set_warnings(isubd_viewer_tests)
    gtest_discover_tests(isubd_viewer_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS viewer
                         ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
    include(golden/goldenTests.cmake)
endif()

# Fuzzer inputs replayed through the fuzz target's own entry point, without libFuzzer: the
# crashes the fuzzer found (kept in fuzz/regressions/mesh/) and the seed corpus (assets/).
add_executable(isubd_mesh_fuzz_replay fuzz/meshReaderFuzzer.cpp fuzz/regressionDriver.cpp)
target_link_libraries(isubd_mesh_fuzz_replay PRIVATE isubd)
isubd_set_warnings(isubd_mesh_fuzz_replay)
add_test(NAME Fuzz.MeshReaderRegressions
         COMMAND isubd_mesh_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/mesh
                 ${PROJECT_SOURCE_DIR}/assets)

# The libFuzzer binary itself (clang; scripts/fuzz.sh configures it).
if(ISUBD_BUILD_FUZZERS)
    add_executable(isubd_mesh_fuzzer fuzz/meshReaderFuzzer.cpp)
    target_link_libraries(isubd_mesh_fuzzer PRIVATE isubd)
    target_link_options(isubd_mesh_fuzzer PRIVATE -fsanitize=fuzzer)
    isubd_set_warnings(isubd_mesh_fuzzer)
endif()
