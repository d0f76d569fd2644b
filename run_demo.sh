#!/usr/bin/env bash
# isubd's main job on a Debian 12 machine, as root: installs the dependencies, builds the
# isubd tool, prints the masks of the seed paper's examples, refines a bundled polygon and
# refines a bundled open quad grid with the ternary 4-point tensor-product scheme, and a
# bundled closed mesh with irregular vertices with Kobbelt's scheme to level 3 (and with the
# ternary 4-point rules on arbitrary topology to level 2), and renders that mesh headless
# with isubd-viewer (OSMesa: no display needed).
# Everything it writes goes to out/.
set -euo pipefail
cd "$(dirname "$0")"
mkdir -p build out

scripts/install-deps.sh
scripts/build.sh release
isubd=build/release/isubd

echo
echo "== The paper's example masks (exact) =="
for scheme in "2 4" "2 6" "3 4" "4 4"; do
    set -- $scheme
    echo
    "$isubd" mask --arity "$1" --points "$2"
done
echo
echo "== Kobbelt's tension omega = 2 on the binary 4-point rule, (3.13) =="
"$isubd" mask --arity 2 --points 4 --tension=-2/16

echo
echo "== Refining the bundled open polygon assets/wave-open.obj =="
"$isubd" curve assets/wave-open.obj --arity 3 --points 6 --ends polynomial --levels 3 \
    -o out/wave-ternary-6pt.obj
"$isubd" curve assets/wave-open.obj --arity 2 --points 4 --levels 4 -o out/wave-binary-4pt.obj

echo
echo "== Refining the bundled open grid assets/grid-open.obj (ternary 4-point, tensor product) =="
"$isubd" refine assets/grid-open.obj --scheme lagrange --arity 3 --points 4 --levels 2 \
    -o out/grid-ternary-4pt.obj

echo
echo "== Refining the bundled closed mesh assets/closed-valences.obj (valences 3, 5, 6, 8) with Kobbelt's scheme =="
"$isubd" refine assets/closed-valences.obj --scheme kobbelt --omega 1 --levels 3 --normals \
    -o out/closed-valences-kobbelt.obj
"$isubd" stencils assets/closed-valences.obj --scheme kobbelt --omega 1 --levels 3 \
    -o out/closed-valences-kobbelt.isst
"$isubd" apply out/closed-valences-kobbelt.isst assets/closed-valences.obj \
    -o out/closed-valences-applied.obj

echo
echo "== The same mesh with the ternary 4-point rules on arbitrary topology (docs/schemes.md) =="
"$isubd" refine assets/closed-valences.obj --scheme lagrange --arity 3 --points 4 --levels 2 \
    --normals -o out/closed-valences-ternary.obj

echo
echo "== From Python: a least-squares fit through the subdivision matrix, an animated cage =="
PYTHONPATH=build/release/python /usr/bin/python3 python/examples/fit_and_animate.py

echo
echo "== In Blender (headless): the add-on on Suzanne, level 3, rendered with Cycles =="
PYTHONPATH=build/release/python blender -b --factory-startup --python-exit-code 1 \
    --python blender/tests/test_addon.py -- --addon-dir blender --cli "$isubd" \
    --render "$PWD/out/suzanne-isubd-cycles.png" 2>&1 | grep -E "^(blender add-on|  rendered)"

echo
echo "== Rendering it headless with isubd-viewer (OSMesa, isophotes) =="
env -u DISPLAY build/release/viewer/isubd-viewer assets/closed-valences.obj --scheme kobbelt \
    --levels 3 --size 800x600 --cage --up z --offscreen out/closed-valences-kobbelt.png
env -u DISPLAY build/release/viewer/isubd-viewer assets/closed-valences.obj --scheme kobbelt \
    --levels 3 --size 800x600 --shading isophote --up z \
    --offscreen out/closed-valences-isophotes.png

echo
echo "run_demo: wrote, in out/:"
echo "  wave-ternary-6pt.obj, wave-binary-4pt.obj   the bundled polygon, refined"
echo "  grid-ternary-4pt.obj                        the bundled grid, ternary 4-point, 2 levels"
echo "  closed-valences-kobbelt.obj                 the bundled closed mesh, Kobbelt, 3 levels, limit normals"
echo "  closed-valences-kobbelt.isst                its stencil table (docs/stencil-format.md),"
echo "  closed-valences-applied.obj                 and that table applied again by isubd apply"
echo "  closed-valences-ternary.obj                 the same mesh, ternary 4-point rules, 2 levels"
echo "  closed-valences-kobbelt.png                 the refined mesh rendered, with its cage"
echo "  closed-valences-isophotes.png               the same in isophotes (smoothness at a glance)"
echo "  suzanne-isubd-cycles.png                    Suzanne through the Blender add-on, level 3, Cycles"
