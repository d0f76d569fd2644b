"""The add-on's live update against Blender's own Subdivision Surface modifier, in one
Blender run (docs/performance.md, "Blender: the live update").

Suzanne refined to level 3 (31,658 vertices): a cage vertex is moved and the view layer
updated, which runs the add-on's depsgraph handler (the table applied to the cage's
evaluated positions, the refined mesh's coordinates replaced); against the same cage with a
Subdivision Surface modifier at level 3 re-evaluated after the same move. Also the parts of
the update: the table's application alone, foreach_set of the coordinates, and Blender's
mesh update. The median of --repeat moves each.

  PYTHONPATH=build/release/python OMP_NUM_THREADS=2 blender -b --factory-startup \
      --python bench/blender_live_bench.py -- --addon-dir blender [--repeat 30] [--smoke]
"""

import argparse
import statistics
import sys
import time

import bpy
import numpy as np

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
parser = argparse.ArgumentParser()
parser.add_argument("--addon-dir", required=True)
parser.add_argument("--repeat", type=int, default=30)
parser.add_argument("--smoke", action="store_true")
args = parser.parse_args(argv)
sys.path.insert(0, args.addon_dir)
import isubd_blender  # noqa: E402

isubd_blender.register()
repeat = 3 if args.smoke else args.repeat


def median_ms(samples):
    return 1e3 * statistics.median(samples)


def moves(ob, update):
    """Times `update` after each of `repeat` moves of one cage vertex."""
    times = []
    for k in range(repeat):
        ob.data.vertices[10].co.z += 0.01 * (1 if k % 2 else -1)
        ob.data.update()
        start = time.perf_counter()
        update()
        times.append(time.perf_counter() - start)
    return times


def view_layer_update():
    bpy.context.view_layer.update()


# The add-on, live.
bpy.ops.wm.read_factory_settings(use_empty=True)
isubd_blender.register() if not hasattr(bpy.types.Object, "isubd") else None
bpy.ops.mesh.primitive_monkey_add()
cage = bpy.context.active_object
bpy.ops.object.isubd_subdivide(levels=3, live=True)
refined = bpy.data.objects[cage.name + ".isubd"]
view_layer_update()
live = moves(cage, view_layer_update)
state = isubd_blender._state[refined.name]
V = state["V"]
apply = []
for _ in range(repeat):
    start = time.perf_counter()
    P = state["table"].apply(V)
    apply.append(time.perf_counter() - start)
flat = P.astype(np.float32).ravel()
foreach = []
for _ in range(repeat):
    start = time.perf_counter()
    refined.data.vertices.foreach_set("co", flat)
    foreach.append(time.perf_counter() - start)
mesh_update = []
for _ in range(repeat):
    start = time.perf_counter()
    refined.data.update()
    mesh_update.append(time.perf_counter() - start)
# Blender's part: the refined mesh re-evaluated after its coordinates change (no cage move,
# so the handler has nothing to do but look).
evaluate_refined = []
for k in range(repeat):
    refined.data.vertices.foreach_set("co", flat + np.float32(1e-4 * (k % 2)))
    refined.data.update()
    start = time.perf_counter()
    view_layer_update()
    evaluate_refined.append(time.perf_counter() - start)
num_refined = len(refined.data.vertices)

# Blender's Subdivision Surface modifier (OpenSubdiv, Catmull-Clark) on the same cage.
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.mesh.primitive_monkey_add()
cage = bpy.context.active_object
modifier = cage.modifiers.new("Subdivision", 'SUBSURF')
modifier.levels = modifier.render_levels = 3


def evaluate_modifier():
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    ob = cage.evaluated_get(depsgraph)
    assert len(ob.data.vertices) > 30000


evaluate_modifier()
subsurf = moves(cage, evaluate_modifier)

ours, theirs = median_ms(live), median_ms(subsurf)
print(f"Suzanne, level 3: {num_refined} refined vertices; median of {repeat} vertex moves")
print(f"isubd live update (view_layer.update)   {ours:8.2f} ms")
print(f"  the table applied (StencilTable.apply) {median_ms(apply):8.2f} ms")
print(f"  foreach_set of the coordinates         {median_ms(foreach):8.2f} ms")
print(f"  Mesh.update (tags the mesh)            {median_ms(mesh_update):8.2f} ms")
print(f"  Blender re-evaluating the refined mesh {median_ms(evaluate_refined):8.2f} ms")
print(f"Subdivision Surface modifier, level 3    {theirs:8.2f} ms")
print(f"ratio isubd / modifier                   {ours / theirs:8.2f} x")
