# cmake --install of the build tree into a scratch prefix, then the installed package imported
# from there (not from the build tree) and used once.
# Arguments: BUILD_DIR, WORK_DIR, PYTHON, PACKAGE_DIR (relative to the prefix).
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}"
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cmake --install failed: ${err}")
endif()
set(check "import isubd, numpy as np, sys
assert isubd.__file__.startswith(sys.argv[1]), isubd.__file__
V, F = isubd.refine(np.eye(4)[:, :3], [[0, 1, 2, 3]], isubd.Kobbelt(), 1)
assert V.shape == (9, 3) and F.shape == (4, 4)
print('installed package:', isubd.__file__)")
execute_process(COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${WORK_DIR}/${PACKAGE_DIR}"
                        "${PYTHON}" -c "${check}" "${WORK_DIR}"
                WORKING_DIRECTORY "${WORK_DIR}" # not the build tree's python/, which holds isubd/
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed package failed: ${out}${err}")
endif()
message(STATUS "${out}")
