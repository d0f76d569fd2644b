find_package(benchmark REQUIRED)

add_executable(isubd_bench stencilBench.cpp fvarLimitBench.cpp)
target_link_libraries(isubd_bench PRIVATE isubd benchmark::benchmark OpenMP::OpenMP_CXX)
target_compile_definitions(isubd_bench PRIVATE ISUBD_ASSETS="${PROJECT_SOURCE_DIR}/assets")
isubd_set_warnings(isubd_bench)

# Creating schemes: the first of its parameters (rules derived) and a repeated one (rules
# shared through stencils/rulesCache.h).
add_executable(isubd_scheme_bench schemeBench.cpp)
target_link_libraries(isubd_scheme_bench PRIVATE isubd benchmark::benchmark_main)
isubd_set_warnings(isubd_scheme_bench)

# The split level of a triangle mesh next to a Kobbelt level, in process, with the isubd
# executable's heap policy (src/cli/heap.cpp): the allocator the CLI refines with, and no
# fresh pages per run to blur the figures.
add_executable(isubd_split_bench splitBench.cpp scanMesh.cpp ${PROJECT_SOURCE_DIR}/src/cli/heap.cpp)
target_link_libraries(isubd_split_bench PRIVATE isubd benchmark::benchmark OpenMP::OpenMP_CXX)
isubd_set_warnings(isubd_split_bench)

# Reading large PLY/OFF files: isubd's checks plus OpenMesh, against OpenMesh alone.
add_executable(isubd_mesh_read_bench meshReadBench.cpp)
target_link_libraries(isubd_mesh_read_bench PRIVATE isubd OpenMeshCore benchmark::benchmark)
isubd_set_warnings(isubd_mesh_read_bench)
# (The same GCC 12 warning about OpenMesh's PropertyT::push_back as for src/isubd/io/meshIO.cpp.)
set_source_files_properties(meshReadBench.cpp PROPERTIES
    COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

# One-shot refinement, whole programs in processes of their own: `isubd refine` against the
# OpenSubdiv program in osdRefine.cpp (Far::PrimvarRefiner, Catmull-Clark).
add_executable(isubd_osd_refine osdRefine.cpp)
target_link_libraries(isubd_osd_refine PRIVATE isubd)
isubd_set_warnings(isubd_osd_refine)
# The same program with the isubd executable's heap policy (src/cli/heap.cpp): the
# comparison on equal terms.
add_executable(isubd_osd_refine_heap osdRefine.cpp ${PROJECT_SOURCE_DIR}/src/cli/heap.cpp)
target_link_libraries(isubd_osd_refine_heap PRIVATE isubd)
isubd_set_warnings(isubd_osd_refine_heap)
add_executable(isubd_refine_bench refineBench.cpp scanMesh.cpp)
target_link_libraries(isubd_refine_bench PRIVATE isubd benchmark::benchmark)
target_compile_definitions(isubd_refine_bench PRIVATE ISUBD_ASSETS="${PROJECT_SOURCE_DIR}/assets"
    ISUBD_CLI="$<TARGET_FILE:isubd_cli>" ISUBD_OSD_REFINE="$<TARGET_FILE:isubd_osd_refine>"
    ISUBD_OSD_REFINE_HEAP="$<TARGET_FILE:isubd_osd_refine_heap>")
add_dependencies(isubd_refine_bench isubd_cli isubd_osd_refine isubd_osd_refine_heap)
isubd_set_warnings(isubd_refine_bench)

# Keeps the benchmark program working; it asserts nothing about time.
if(ISUBD_BUILD_TESTS)
    add_test(NAME Benchmarks.SmokeRun
             COMMAND isubd_bench --benchmark_filter=lagrange-3ary-4pt/2/
                     --benchmark_min_time=0.01)
    add_test(NAME Benchmarks.FVarLimitSmokeRun
             COMMAND isubd_bench --benchmark_filter=valences1k/3$
                     --benchmark_min_time=0.01)
    add_test(NAME Benchmarks.SchemeSmokeRun
             COMMAND isubd_scheme_bench --benchmark_filter=kobbelt/repeat
                     --benchmark_min_time=0.01)
    add_test(NAME Benchmarks.SplitSmokeRun
             COMMAND isubd_split_bench --benchmark_filter=BM_SplitLevel/smooth/2t
                     --benchmark_min_time=0.01)
    add_test(NAME Benchmarks.RefineSmokeRun
             COMMAND isubd_refine_bench --benchmark_filter=valences1k/3)
    add_test(NAME Benchmarks.MeshReadSmokeRun
             COMMAND isubd_mesh_read_bench --benchmark_min_time=0.01)
endif()

# Large-mesh memory check, run by run_tests.sh on the Release build (not under sanitizers,
# whose shadow memory would dwarf the estimate).
add_executable(isubd_scale_check scaleCheck.cpp)
target_link_libraries(isubd_scale_check PRIVATE isubd isubd_tools)
target_compile_definitions(isubd_scale_check PRIVATE ISUBD_ASSETS="${PROJECT_SOURCE_DIR}/assets")
isubd_set_warnings(isubd_scale_check)

# Per-frame evaluation on the GL evaluators (EGL, llvmpipe here) against the CPU ones.
if(ISUBD_BUILD_VIEWER)
    add_executable(isubd_gl_eval_bench glEvalBench.cpp)
    target_link_libraries(isubd_gl_eval_bench PRIVATE isubd_viewer_gl benchmark::benchmark)
    target_compile_definitions(isubd_gl_eval_bench PRIVATE
        ISUBD_ASSETS="${PROJECT_SOURCE_DIR}/assets")
    isubd_set_warnings(isubd_gl_eval_bench)
    if(ISUBD_BUILD_TESTS)
        add_test(NAME Benchmarks.GlEvalSmokeRun
                 COMMAND isubd_gl_eval_bench --benchmark_filter=/level:2/
                         --benchmark_min_time=0.01)
        set_tests_properties(Benchmarks.GlEvalSmokeRun PROPERTIES LABELS egl
                             ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
    endif()
endif()
