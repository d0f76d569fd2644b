#!/usr/bin/env bash
# Renders the README's pictures (docs/images/*.png) headless with isubd-viewer.
# Usage: scripts/render_readme_images.sh [build dir, default build/release]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
viewer="$build/viewer/isubd-viewer"
[ -x "$viewer" ] || { echo "render_readme_images: no viewer at $viewer (build first)" >&2; exit 1; }
cd "$root"
mkdir -p docs/images
# The assets have z up.
render() { env -u DISPLAY "$viewer" "$@" --size 480x360 --up z; }
render assets/closed-valences.obj --scheme kobbelt --levels 3 --cage \
    --offscreen docs/images/kobbelt-valences.png
render assets/closed-valences.obj --scheme kobbelt --levels 3 --shading isophote \
    --offscreen docs/images/kobbelt-valences-isophotes.png
render assets/grid-open.obj --scheme lagrange --arity 3 --points 4 --levels 2 --cage \
    --offscreen docs/images/lagrange-ternary-grid.png
render assets/creased-grid.obj --scheme kobbelt --levels 4 --shading isophote \
    --camera 10,50,3 --offscreen docs/images/kobbelt-crease-isophotes.png
render assets/fin.obj --scheme kobbelt --levels 3 --shading isophote --camera 35,30,3 \
    --offscreen docs/images/kobbelt-fin-isophotes.png
render assets/semisharp-cubes.obj --scheme kobbelt --levels 4 --camera 15,25,2.2 \
    --offscreen docs/images/kobbelt-semisharp-cubes.png
