# Installs the isubd build tree into a scratch prefix, then configures, builds and runs a
# consumer project against it with find_package(isubd).
# Arguments: ISUBD_BUILD_DIR, CONSUMER_SOURCE_DIR, WORK_DIR.
set(PROJECT_DIR "${CONSUMER_SOURCE_DIR}")
include("${CMAKE_CURRENT_LIST_DIR}/installAndBuild.cmake")
run("${WORK_DIR}/build/consumer")
