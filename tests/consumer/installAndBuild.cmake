# Included by run.cmake and runRenderer.cmake: installs the isubd build tree into a scratch
# prefix and configures and builds a project against it with find_package(isubd).
# Needs ISUBD_BUILD_DIR, PROJECT_DIR (the project's sources) and WORK_DIR, optionally
# CONFIGURE_ARGS (more cmake arguments); defines run().
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
function(run)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}")
    endif()
    message(STATUS "${out}")
endfunction()
run(${CMAKE_COMMAND} --install "${ISUBD_BUILD_DIR}" --prefix "${prefix}")
run(${CMAKE_COMMAND} -S "${PROJECT_DIR}" -B "${WORK_DIR}/build" -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release ${CONFIGURE_ARGS})
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
