#!/usr/bin/env bash
# Counts the isubd headers, and their lines, that the renderer example's includes pull in
# (docs/architecture.md): g++ -MM on examples/renderer/rendererKobbelt.cpp against the
# source tree. Usage: scripts/renderer_includes.sh [--list]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
include=$(mktemp -d)
trap 'rm -rf "$include"' EXIT
# The build maps isubd/stencils/ onto stencils/; do the same without a build.
mkdir -p "$include/isubd"
ln -s "$root/stencils" "$include/isubd/stencils"
headers=$(g++ -std=c++17 -MM -I src -I "$include" examples/renderer/rendererKobbelt.cpp |
    tr -s ' \\\n' '\n' | grep '\.h$' | xargs -n1 realpath | grep "^$root/" | sort -u)
echo "$(wc -l <<<"$headers") isubd headers, $(xargs cat <<<"$headers" | wc -l) lines"
if [ "${1:-}" = "--list" ]; then
    sed "s|^$root/||" <<<"$headers"
fi
