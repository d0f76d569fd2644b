#!/bin/sh
# Smoke test of the window mode: opens the GLFW window under Xvfb, renders frames, saves a
# screenshot through key P's code path, exits; the screenshot must show the same picture as
# the headless golden: both modes draw into the same multisampled framebuffer.
# Usage: windowSmoke.sh VIEWER COMPARE ROOT OUTDIR
set -eu
viewer=$1 compare=$2 root=$3 out=$4
mkdir -p "$out"
shot="$out/window-cube-kobbelt-l3.png"
rm -f "$shot"
cd "$root"
if ! command -v xvfb-run >/dev/null; then
    echo "xvfb-run is missing (apt-get install xvfb xauth; scripts/install-deps.sh does)" >&2
    exit 1
fi
xvfb-run -a -s "-screen 0 640x480x24" "$viewer" assets/cube.obj --scheme kobbelt --levels 3 \
    --size 320x240 --cage --up z --normals faces --frames 3 --screenshot "$shot"
test -s "$shot"
"$compare" "$shot" tests/golden/cube-kobbelt-l3.png "$out/window-cube-kobbelt-l3.diff.png" \
    --tolerance 2 --max-fraction 0.001
