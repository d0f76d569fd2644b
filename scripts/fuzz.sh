#!/usr/bin/env bash
# Fuzzes the dependency-free stencil reader with libFuzzer under ASan and UBSan for a
# bounded time (default 60 s), starting from a seed corpus of tables isubd writes.
# Usage: scripts/fuzz.sh [SECONDS]. Needs clang and libclang-rt-14-dev (install-deps.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
dir="$root/build/fuzz"
mkdir -p "$dir/corpus" "$dir/artifacts"
isubd="$root/build/release/isubd"

# Seeds: small tables of each kind the writer produces.
"$isubd" stencils grid:2x2 --levels 1 -o "$dir/corpus/grid-float.isst" 2>/dev/null
"$isubd" stencils grid:2x1 --levels 1 --precision double -o "$dir/corpus/grid-double.isst" 2>/dev/null
"$isubd" stencils "$root/assets/cube.obj" --scheme kobbelt --levels 1 --per-level \
    -o "$dir/corpus/cube-cascading.isst" 2>/dev/null
"$isubd" stencils torus:3x3 --arity 3 --levels 1 -o "$dir/corpus/torus-ternary.isst" 2>/dev/null

clang++ -std=c++11 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
    -I "$root/src/isubd/io" "$root/tests/fuzz/stencilReaderFuzzer.cpp" -o "$dir/stencilReaderFuzzer"
echo "fuzz: running the stencil reader fuzzer for ${seconds} s"
"$dir/stencilReaderFuzzer" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -artifact_prefix="$dir/artifacts/" "$dir/corpus" 2>"$dir/fuzz.log" ||
    { tail -n 40 "$dir/fuzz.log" >&2; echo "fuzz: the reader fuzzer found a failure" >&2; exit 1; }
echo "fuzz: $(grep -E '^Done [0-9]+ runs' "$dir/fuzz.log" | tail -n 1), no failure"
