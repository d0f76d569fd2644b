#!/bin/sh
# Builds examples/applyStencils.cpp with only the reader header and runs it on tables that
# isubd writes. Arguments: SOURCE_DIR WORK_DIR; environment: CXX, ISUBD.
set -eu
src=$1
work=$2
mkdir -p "$work"
"$CXX" -std=c++11 -Wall -Wextra -Werror -I "$src/src/isubd/io" "$src/examples/applyStencils.cpp" \
    -o "$work/applyStencils"
"$ISUBD" stencils "$src/assets/grid-open.obj" --arity 3 --levels 2 -o "$work/grid.isst"
"$ISUBD" stencils "$src/assets/prism-mixed.obj" --scheme kobbelt --levels 2 --precision double \
    -o "$work/prism.isst"
"$ISUBD" stencils "$src/assets/uv-seam.obj" --scheme kobbelt --levels 2 --per-level \
    -o "$work/uv.isst"
"$work/applyStencils" "$work/grid.isst"
"$work/applyStencils" "$work/prism.isst"
"$work/applyStencils" "$work/uv.isst" >"$work/uv.txt"
grep "uv channel" "$work/uv.txt"
