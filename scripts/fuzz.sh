#!/usr/bin/env bash
# Fuzzes, with libFuzzer under ASan and UBSan, for a bounded time or number of inputs each:
#   1. the dependency-free stencil reader, from tables isubd writes;
#   2. the mesh path (OBJ with tags, PLY, OFF -> validation -> refiner -> one level), from
#      assets/, small PLY/OFF files and the checked-in regressions.
# A failure prints the crashing input's path: fix it, then keep the input in
# tests/fuzz/regressions/mesh/ (ctest replays it).
# Usage: scripts/fuzz.sh [SECONDS]   explore for that long (default 45 s);
#        scripts/fuzz.sh --runs N M  exactly N stencil-reader and M mesh inputs (CI): the
#                                    same amount of work on a slow machine as on a fast one.
# Needs clang and libclang-rt-14-dev (install-deps.sh) and the release build's isubd.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "--runs" ]; then
    [ $# -eq 3 ] || { echo "usage: scripts/fuzz.sh --runs STENCIL_RUNS MESH_RUNS" >&2; exit 2; }
    runs=("$2" "$3")
    seconds=600 # a cap only, far above what the runs take
else
    runs=(-1 -1)
    seconds=${1:-45}
fi
dir="$root/build/fuzz"
# Counted runs start from the seeds alone (a corpus kept from earlier runs changes the
# sequence); timed runs go on from the corpus they left.
[ "${runs[0]}" -lt 0 ] || rm -rf "$dir/corpus" "$dir/mesh-corpus"
mkdir -p "$dir/corpus" "$dir/mesh-corpus" "$dir/artifacts"
isubd="$root/build/release/isubd"

# Runs fuzzer $1 (named $2) for $3 inputs (-1: for the time) on corpus directories $4...;
# fails with the crashing input.
run_fuzzer() {
    local binary=$1 name=$2 count=$3
    shift 3
    if [ "$count" -ge 0 ]; then
        echo "fuzz: running the $name fuzzer on $count inputs"
    else
        echo "fuzz: running the $name fuzzer for ${seconds} s"
    fi
    # A fixed seed: nearly the same inputs on every run (the mesh fuzzer drifts a little:
    # some of the library's coverage depends on more than the input).
    OMP_NUM_THREADS=1 "$binary" -seed=1 -runs="$count" -max_total_time="$seconds" \
        -rss_limit_mb=2048 -timeout=10 \
        -max_len=8192 -artifact_prefix="$dir/artifacts/$name-" "$@" 2>"$dir/$name.log" ||
        { tail -n 40 "$dir/$name.log" >&2; echo "fuzz: the $name fuzzer found a failure" >&2; exit 1; }
    echo "fuzz: $name: $(grep -E '^Done [0-9]+ runs' "$dir/$name.log" | tail -n 1), no failure"
}

# Seeds: small tables of each kind the writer produces (and the version-1 files kept as tests).
cp "$root"/tests/data/v1-*.isst "$dir/corpus/"
"$isubd" stencils grid:2x2 --levels 1 -o "$dir/corpus/grid-float.isst" 2>/dev/null
"$isubd" stencils grid:2x1 --levels 1 --precision double -o "$dir/corpus/grid-double.isst" 2>/dev/null
"$isubd" stencils "$root/assets/cube.obj" --scheme kobbelt --levels 1 --per-level \
    -o "$dir/corpus/cube-cascading.isst" 2>/dev/null
"$isubd" stencils torus:3x3 --arity 3 --levels 1 -o "$dir/corpus/torus-ternary.isst" 2>/dev/null
# Version 2 with a face-varying channel (texture coordinates with a seam), both layouts.
"$isubd" stencils "$root/assets/uv-seam.obj" --scheme kobbelt --levels 1 \
    -o "$dir/corpus/uv-factorized.isst" 2>/dev/null
"$isubd" stencils "$root/assets/uv-seam.obj" --scheme kobbelt --levels 1 --per-level \
    --precision double -o "$dir/corpus/uv-cascading.isst" 2>/dev/null

clang++ -std=c++11 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
    -I "$root/src/isubd/io" "$root/tests/fuzz/stencilReaderFuzzer.cpp" -o "$dir/stencilReaderFuzzer"
run_fuzzer "$dir/stencilReaderFuzzer" stencil-reader "${runs[0]}" "$dir/corpus"

# The mesh fuzzer links the whole library: a clang build of its own, that one target only.
ISUBD_TARGETS=isubd_mesh_fuzzer "$root/scripts/build.sh" fuzz-mesh -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISUBD_SANITIZE=address,undefined,fuzzer-no-link \
    -DISUBD_BUILD_FUZZERS=ON -DISUBD_BUILD_BENCHMARKS=OFF -DISUBD_BUILD_PYTHON=OFF
# Seeds beyond assets/ and the regressions: a PLY and an OFF file as isubd writes them.
"$isubd" refine "$root/assets/cube.obj" --scheme kobbelt --levels 1 -o "$dir/mesh-corpus/cube.ply" 2>/dev/null
"$isubd" refine grid:3x2 --levels 1 -o "$dir/mesh-corpus/grid.off" 2>/dev/null
run_fuzzer "$root/build/fuzz-mesh/tests/isubd_mesh_fuzzer" mesh "${runs[1]}" "$dir/mesh-corpus" \
    "$root/assets" "$root/tests/fuzz/regressions/mesh"
