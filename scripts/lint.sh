#!/usr/bin/env bash
# Static analysis of isubd's own sources (src/, stencils/, viewer/, tests/, bench/;
# LINT_DIRS to change): clang-tidy with the checked-in .clang-tidy, then cppcheck. Exits
# non-zero on any finding.
# Usage: scripts/lint.sh [BUILD_DIR]   (default build/release; it needs the build's
# compile_commands.json, which CMakeLists.txt always writes; configured here if missing).
# Needs clang-tidy and cppcheck (install-deps.sh). Two jobs: the machines have two cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath "${1:-$root/build/release}")
jobs=${LINT_JOBS:-2}
dirs=${LINT_DIRS:-src stencils viewer tests bench python}
if [ ! -f "$build/compile_commands.json" ]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi

# Our translation units in the compile database (not the build tree, not tests/consumer,
# which is a separate project).
mapfile -t files < <(python3 - "$build/compile_commands.json" "$root" "$dirs" <<'PY'
import json, os, sys
root = os.path.realpath(sys.argv[2])
dirs = tuple(sys.argv[3].split())
for entry in json.load(open(sys.argv[1])):
    path = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
    rel = os.path.relpath(path, root)
    if rel.split(os.sep)[0] in dirs and not rel.startswith(os.path.join("tests", "consumer")):
        print(path)
PY
)
mapfile -t files < <(printf '%s\n' "${files[@]}" | sort -u)
echo "lint: clang-tidy on ${#files[@]} files ($jobs jobs)"
start=$SECONDS
log="$build/clang-tidy.log"
# GCC-only warning flags in the database are not clang's business.
if ! run-clang-tidy -p "$build" -j "$jobs" -quiet -extra-arg=-Wno-unknown-warning-option \
    "${files[@]}" >"$log" 2>&1 ||
    grep -qE '(warning|error):' "$log"; then
    grep -E -A3 '(warning|error):' "$log" | head -n 80 >&2
    echo "lint: clang-tidy found problems (all of them: $log)" >&2
    exit 1
fi
echo "lint: clang-tidy clean in $((SECONDS - start)) s"

start=$SECONDS
# Included headers are checked through the sources; system and dependency headers are not
# (missingIncludeSystem). unusedFunction is off: the library's API is used by its callers.
cppcheck --enable=warning,performance,portability --error-exitcode=1 --inline-suppr -q \
    --std=c++17 --language=c++ -j "$jobs" --suppress=missingIncludeSystem \
    -I "$root/src" -I "$build/include" -D__linux__ -DISUBD_ASSETS='"assets"' \
    "${files[@]}"
echo "lint: cppcheck clean in $((SECONDS - start)) s"
