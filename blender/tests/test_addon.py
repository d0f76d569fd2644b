"""The add-on in headless Blender, against `isubd refine` on the same cage written as OBJ.

  blender -b --factory-startup --python-exit-code 1 --python blender/tests/test_addon.py -- \
      --addon-dir blender --cli build/release/isubd [--render OUT.png]

ctest runs it (Blender.AddOn) with PYTHONPATH at the build's python/. Exits non-zero on the
first failure, with the failing check named."""

import argparse
import os
import pathlib
import subprocess
import sys
import tempfile

import bpy
import numpy as np

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
parser = argparse.ArgumentParser()
parser.add_argument("--addon-dir", required=True)
parser.add_argument("--cli", required=True)
parser.add_argument("--render")
args = parser.parse_args(argv)
sys.path.insert(0, args.addon_dir)

import isubd_blender  # noqa: E402

isubd_blender.register()
TMP = pathlib.Path(tempfile.mkdtemp(prefix="isubd-blender-"))


def fresh_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    isubd_blender._state.clear()


def monkey():
    bpy.ops.mesh.primitive_monkey_add()
    return bpy.context.active_object


def write_obj(path, a):
    """The cage's arrays as OBJ with v, vt, f v/vt and t crease/corner tags (0-based)."""
    counts, indices = a["F"]
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in a["V"]]
    uv = a["uvs"][0] if a["uvs"] else None
    if uv:
        lines += [f"vt {u!r} {v!r}" for u, v in uv[1]]
    at = 0
    for c in counts:
        corners = []
        for k in range(at, at + c):
            corners.append(f"{indices[k] + 1}/{uv[2][k] + 1}" if uv else f"{indices[k] + 1}")
        lines.append("f " + " ".join(corners))
        at += c
    if a["creases"] is not None:
        for (i, j), s in zip(*a["creases"]):
            lines.append(f"t crease 2/1/0 {i} {j} {s!r}")
    if a["corners"] is not None:
        for v, s in zip(*a["corners"]):
            lines.append(f"t corner 1/1/0 {v} {s!r}")
    pathlib.Path(path).write_text("\n".join(lines) + "\n")


def read_obj(path):
    V, vt, F, FT = [], [], [], []
    for line in pathlib.Path(path).read_text().splitlines():
        w = line.split()
        if not w:
            continue
        if w[0] == "v":
            V.append([float(x) for x in w[1:4]])
        elif w[0] == "vt":
            vt.append([float(x) for x in w[1:3]])
        elif w[0] == "f":
            F.append([int(c.split("/")[0]) - 1 for c in w[1:]])
            if "/" in w[1]:
                FT.append([int(c.split("/")[1]) - 1 for c in w[1:]])
    return np.array(V), np.array(F), np.array(vt), np.array(FT)


def cli_refine(cage, levels, extra=()):
    a = isubd_blender._cage_arrays(cage, bpy.context.evaluated_depsgraph_get())
    obj, out = TMP / "cage.obj", TMP / "refined.obj"
    write_obj(obj, a)
    subprocess.run([args.cli, "refine", str(obj), "--scheme", "kobbelt", "--levels",
                    str(levels), *extra, "-o", str(out)], check=True, capture_output=True)
    return read_obj(out), a


def mesh_arrays(ob):
    me = ob.data
    V = np.empty(3 * len(me.vertices))
    me.vertices.foreach_get("co", V)
    loops = np.empty(len(me.loops), np.int32)
    me.loops.foreach_get("vertex_index", loops)
    uv = None
    if me.uv_layers:
        uv = np.empty(2 * len(me.loops))
        me.uv_layers[0].data.foreach_get("uv", uv)
        uv = uv.reshape(-1, 2)
    return V.reshape(-1, 3), loops.reshape(-1, 4), uv


def subdivide(cage, **settings):
    bpy.context.view_layer.objects.active = cage
    cage.select_set(True)
    result = bpy.ops.object.isubd_subdivide(**settings)
    return result, bpy.data.objects.get(cage.name + ".isubd")


def check(condition, what):
    if not condition:
        raise AssertionError(what)
    print(f"  ok: {what}")


def test_suzanne_equals_the_cli():
    for levels in (1, 2, 3):
        fresh_scene()
        cage = monkey()
        cage.location, cage.rotation_euler = (0.5, -1.0, 2.0), (0.3, 0.0, 1.2)
        result, ob = subdivide(cage, levels=levels, live=False)
        check(result == {'FINISHED'} and ob is not None, f"operator ran at level {levels}")
        (V, F, VT, FT), a = cli_refine(cage, levels)
        P, faces, uv = mesh_arrays(ob)
        check(np.array_equal(faces, F), f"level {levels}: faces equal the CLI's ({len(F)})")
        check(np.abs(P - V).max() < 1e-6, f"level {levels}: vertices equal the CLI's (1e-6)")
        check(np.abs(uv - VT[FT.ravel()]).max() < 1e-6, f"level {levels}: UVs equal the CLI's")
        # Interpolatory: every cage vertex is a refined vertex.
        d = np.linalg.norm(P[None, :, :] - a["V"][:, None, :], axis=2).min(axis=1)
        check(d.max() < 1e-6, f"level {levels}: every cage vertex is interpolated")
        bpy.context.view_layer.update()
        difference = np.abs(np.array(ob.matrix_world) - np.array(cage.matrix_world)).max()
        check(difference < 1e-6 and abs(ob.location.z - 2.0) < 1e-6, "the cage's transform")


def test_creases_map_as_blender_maps_them():
    fresh_scene()
    cage = monkey()
    me = cage.data
    crease = np.zeros(len(me.edges))
    crease[0], crease[5] = 1.0, 0.5
    me.edges.foreach_set("crease", crease)
    me.update()
    a = isubd_blender._cage_arrays(cage, bpy.context.evaluated_depsgraph_get())
    sharp = dict(zip(map(tuple, a["creases"][0]), a["creases"][1]))
    e0, e5 = tuple(me.edges[0].vertices), tuple(me.edges[5].vertices)
    check(sharp[e0] == 10.0 and sharp[e5] == 2.5, "crease 1.0 -> sharpness 10, 0.5 -> 2.5")
    result, ob = subdivide(cage, levels=2, live=False)
    (V, F, _, _), _ = cli_refine(cage, 2)
    P, _, _ = mesh_arrays(ob)
    check(np.abs(P - V).max() < 1e-6, "creased Suzanne equals the CLI with t crease tags")


def test_materials_and_smooth_flags_follow_the_parent_faces():
    fresh_scene()
    cage = monkey()
    for name in ("A", "B"):
        cage.data.materials.append(bpy.data.materials.new(name))
    mi = np.zeros(len(cage.data.polygons), np.int32)
    mi[::3] = 1
    cage.data.polygons.foreach_set("material_index", mi)
    sm = np.zeros(len(cage.data.polygons), bool)
    sm[::2] = True
    cage.data.polygons.foreach_set("use_smooth", sm)
    cage.data.update()
    _, ob = subdivide(cage, levels=2, live=False)
    child = np.empty(len(ob.data.polygons), np.int32)
    ob.data.polygons.foreach_get("material_index", child)
    smooth = np.empty(len(ob.data.polygons), bool)
    ob.data.polygons.foreach_get("use_smooth", smooth)
    # Level 1 splits a k-gon into k quads, level 2 each quad into 4: children in order.
    per = np.array([4 * p.loop_total for p in cage.data.polygons])
    parent = np.repeat(np.arange(len(per)), per)
    check(np.array_equal(child, mi[parent]), "each child face keeps its parent's material")
    check(np.array_equal(smooth, sm[parent]), "and its smooth flag")
    check([m.name for m in ob.data.materials] == ["A", "B"], "the cage's materials")


def test_live_updates_without_rebuilding():
    fresh_scene()
    cage = monkey()
    _, ob = subdivide(cage, levels=2, live=True)
    builds = isubd_blender.stats["builds"]

    def expected():
        (V, _, _, _), _ = cli_refine(cage, 2)
        return V

    # A vertex moved (as edit mode would, through the mesh data).
    cage.data.vertices[10].co.z += 0.3
    cage.data.update()
    bpy.context.view_layer.update()
    P, _, _ = mesh_arrays(ob)
    check(np.abs(P - expected()).max() < 1e-6, "a moved cage vertex updates the refined mesh")
    # A shape key's value.
    cage.shape_key_add(name="Basis")
    key = cage.shape_key_add(name="Up")
    for p in key.data:
        p.co.z += 0.2 * p.co.x
    key.value = 0.7
    bpy.context.view_layer.update()
    P, _, _ = mesh_arrays(ob)
    check(np.abs(P - expected()).max() < 1e-6, "a shape key's value updates it")
    # A keyframed frame change.
    key.value = 0.0
    key.keyframe_insert("value", frame=1)
    key.value = 1.0
    key.keyframe_insert("value", frame=10)
    bpy.context.scene.frame_set(5)
    P, _, _ = mesh_arrays(ob)
    check(np.abs(P - expected()).max() < 1e-6, "a keyframed frame change updates it")
    # A move in edit mode (bmesh), as the viewport's grab does.
    import bmesh
    bpy.context.view_layer.objects.active = cage
    bpy.ops.object.mode_set(mode='EDIT')
    bm = bmesh.from_edit_mesh(cage.data)
    bm.verts.ensure_lookup_table()
    bm.verts[20].co.x += 0.25
    bmesh.update_edit_mesh(cage.data)
    bpy.context.view_layer.update()
    P, _, _ = mesh_arrays(ob)
    check(np.abs(P - expected()).max() < 1e-6, "an edit-mode move updates it")
    bpy.ops.object.mode_set(mode='OBJECT')
    bpy.context.view_layer.update()
    check(isubd_blender.stats["builds"] == builds, "none of these rebuilt the table")
    # A topology change rebuilds once.
    for k in list(cage.data.shape_keys.key_blocks)[::-1]:
        cage.shape_key_remove(k)
    bpy.context.view_layer.objects.active = cage
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    bpy.ops.mesh.subdivide(number_cuts=1)
    bpy.ops.object.mode_set(mode='OBJECT')
    bpy.context.view_layer.update()
    check(isubd_blender.stats["builds"] == builds + 1, "a topology change rebuilt it once")
    P, _, _ = mesh_arrays(ob)
    check(np.abs(P - expected()).max() < 1e-6, "and the rebuilt mesh equals the CLI's")


def test_a_saved_file_keeps_the_settings_and_rebuilds_on_load():
    fresh_scene()
    cage = monkey()
    subdivide(cage, levels=2, live=True, omega=0.5)
    path = TMP / "saved.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    isubd_blender._state.clear()
    bpy.ops.wm.open_mainfile(filepath=str(path))
    ob = bpy.data.objects["Suzanne.isubd"]
    check(ob.isubd.live and ob.isubd.levels == 2 and ob.isubd.omega == 0.5 and
          ob.isubd.cage.name == "Suzanne", "the settings are kept in the .blend")
    check("Suzanne.isubd" in isubd_blender._state, "the table is rebuilt on load")
    cage = bpy.data.objects["Suzanne"]
    cage.data.vertices[3].co.y -= 0.2
    cage.data.update()
    bpy.context.view_layer.update()
    (V, _, _, _), _ = cli_refine(cage, 2, ["--omega", "1/2"])
    P, _, _ = mesh_arrays(ob)
    check(np.abs(P - V).max() < 1e-6, "and it follows the cage again")


def test_a_refused_mesh_reports_one_line_and_creates_nothing():
    fresh_scene()
    me = bpy.data.meshes.new("eight")
    # A figure-eight face: vertex 0 twice.
    me.from_pydata([(0, 0, 0), (1, 0, 0), (1, 1, 0), (-1, 0, 0), (-1, -1, 0)], [],
                   [(0, 1, 2, 0, 3, 4)])
    ob = bpy.data.objects.new("eight", me)
    bpy.context.scene.collection.objects.link(ob)
    before = len(bpy.data.objects)
    message = []
    try:
        subdivide(ob, levels=1)
    except RuntimeError as e:  # the operator's error report, raised in background mode
        message = str(e).strip().splitlines()
    check(len(message) == 1 and "isubd: eight: face 0 repeats vertex 0" in message[0],
          f"the figure-eight face is refused in one line: {message}")
    check(bpy.data.objects.get("eight.isubd") is None, "no refined object")
    check(len(bpy.data.objects) == before, "nothing was created")


def render(path):
    fresh_scene()
    cage = monkey()
    bpy.ops.object.shade_smooth()  # the refined faces keep it
    _, ob = subdivide(cage, levels=3, live=False)
    cage.hide_render = True
    scene = bpy.context.scene
    bpy.ops.object.camera_add(location=(0, -5.2, 0.35), rotation=(1.5, 0, 0))
    scene.camera = bpy.context.active_object
    bpy.ops.object.light_add(type='SUN', rotation=(0.9, 0.2, -0.6))
    bpy.context.active_object.data.energy = 3.0
    scene.render.engine = 'CYCLES'
    scene.cycles.device = 'CPU'
    scene.cycles.samples = 32
    scene.cycles.seed = 1
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 240, 180
    scene.render.resolution_percentage = 100
    scene.render.filepath = str(path)
    bpy.ops.render.render(write_still=True)
    print(f"  rendered {path}")


tests = [test_suzanne_equals_the_cli, test_creases_map_as_blender_maps_them,
         test_materials_and_smooth_flags_follow_the_parent_faces,
         test_live_updates_without_rebuilding,
         test_a_saved_file_keeps_the_settings_and_rebuilds_on_load,
         test_a_refused_mesh_reports_one_line_and_creates_nothing]
for t in tests:
    print(t.__name__)
    t()
if args.render:
    render(args.render)
print(f"blender add-on: {len(tests)} tests passed")
