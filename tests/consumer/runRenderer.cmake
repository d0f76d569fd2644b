# Builds examples/renderer against the installed package, runs it, and checks its refined
# cube against `isubd refine` of the cage it wrote (same scheme and levels,
# Osd::CpuEvaluator in both).
# Arguments: ISUBD_BUILD_DIR, EXAMPLE_SOURCE_DIR, WORK_DIR, ISUBD_CLI, PYTHON, COMPARE.
set(PROJECT_DIR "${EXAMPLE_SOURCE_DIR}")
include("${CMAKE_CURRENT_LIST_DIR}/installAndBuild.cmake")
set(out "${WORK_DIR}/out")
file(MAKE_DIRECTORY "${out}")
run("${WORK_DIR}/build/rendererKobbelt" "${out}" 3)
run("${ISUBD_CLI}" refine "${out}/cage.obj" --scheme kobbelt --omega 1 --levels 3
    --evaluator osd-cpu -o "${out}/cli.obj")
run("${PYTHON}" "${COMPARE}" "${out}/kobbelt.obj" "${out}/cli.obj" 1e-6)
