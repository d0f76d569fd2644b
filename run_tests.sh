#!/usr/bin/env bash
# Runs isubd's whole test suite on a Debian 12 machine, as root:
#   1. installs the dependencies (apt-get, only what is missing),
#   2. builds and runs every test (ctest) in a Release build,
#   3. fuzzes the stencil-file reader and the mesh reading path (libFuzzer, ASan, UBSan) on
#      a fixed number of inputs from a fixed seed, the same work on every machine (here
#      30-45 s and about 240 s),
#   4. builds and runs every test again under AddressSanitizer + UndefinedBehaviorSanitizer,
#   5. builds and runs the thread-safety test under ThreadSanitizer.
# Between 2 and 3 it runs the scale check (bench/scaleCheck.cpp) on the Release build.
# Pass --quick to skip steps 3 to 5.
set -euo pipefail
cd "$(dirname "$0")"
mkdir -p build

scripts/install-deps.sh

scripts/build.sh release
echo "run_tests: Release build, running ctest"
ctest --test-dir build/release --output-on-failure -j "$(nproc)" | tail -n 25
echo "run_tests: scale check (1M and 10k faces, irregular meshes; peak RSS against the memory estimate)"
build/release/bench/isubd_scale_check

if [ "${1:-}" != "--quick" ]; then
    scripts/fuzz.sh --runs 5000000 120000
    # The Python package stays out: an ASan module cannot load into an uninstrumented Python.
    scripts/build.sh sanitize -DISUBD_SANITIZE=address,undefined -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DISUBD_BUILD_BENCHMARKS=OFF -DISUBD_BUILD_PYTHON=OFF
    echo "run_tests: AddressSanitizer + UndefinedBehaviorSanitizer build, running ctest"
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
        ctest --test-dir build/sanitize --output-on-failure -j "$(nproc)"
    # ThreadSanitizer on the thread-safety test alone. libgomp is not instrumented, so
    # OpenMP stays on one thread and the test's own std::threads give the concurrency
    # (docs/reliability.md).
    ISUBD_TARGETS=isubd_thread_tests scripts/build.sh tsan -DISUBD_SANITIZE=thread \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISUBD_BUILD_BENCHMARKS=OFF -DISUBD_BUILD_PYTHON=OFF
    echo "run_tests: ThreadSanitizer build, running the thread-safety test"
    OMP_NUM_THREADS=1 TSAN_OPTIONS=halt_on_error=1 build/tsan/tests/isubd_thread_tests
fi
