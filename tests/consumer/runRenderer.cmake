# Builds examples/renderer against the installed package, runs it, and checks its refined
# mesh (v from the vertex table, vt from the UV table, vn from the limit table, each
# through Osd::CpuEvaluator and indexed in its own numbering) against
# `isubd refine --normals` of the cage it wrote: the same scheme, omega and levels, the
# limit table through Osd::CpuEvaluator too.
# Arguments: ISUBD_BUILD_DIR, EXAMPLE_SOURCE_DIR, WORK_DIR, ISUBD_CLI, PYTHON, COMPARE.
set(PROJECT_DIR "${EXAMPLE_SOURCE_DIR}")
include("${CMAKE_CURRENT_LIST_DIR}/installAndBuild.cmake")
set(out "${WORK_DIR}/out")
file(MAKE_DIRECTORY "${out}")
run("${WORK_DIR}/build/rendererKobbelt" "${out}" 3)
run("${ISUBD_CLI}" refine "${out}/cage.obj" --scheme kobbelt --omega 1 --levels 3
    --evaluator osd-cpu --normals -o "${out}/cli.obj")
# Compared corner by corner (the two number their vertices differently on the example's
# non-manifold fin). Tolerances: float rounding, a few units of 6e-8 on values of size 1.
# The example's positions come from its vertex table, the CLI's from its limit table
# (the same weights, summed in another order); the CLI refines UVs in double, the example
# through a float table; normals get a wider margin for the cross product's cancellation.
# Measured: 1.4e-7, 6.3e-8 and 1.2e-7.
run("${PYTHON}" "${COMPARE}" "${out}/kobbelt.obj" "${out}/cli.obj" 1e-6 1e-6 1e-5)
