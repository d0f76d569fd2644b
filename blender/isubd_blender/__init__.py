"""isubd for Blender: interpolatory subdivision (Kobbelt's scheme and the n-ary Lagrange
rules) as an operator and a live refined copy of the cage that follows edits, shape keys and
animation by re-applying one stencil table. docs/blender.md."""

bl_info = {
    "name": "isubd: Interpolatory Subdivision",
    "author": "the isubd developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Object > Interpolatory Subdivision; Properties > Object > isubd",
    "description": "Interpolatory subdivision surfaces (Kobbelt, n-ary Lagrange) through "
                   "stencil tables, live on edits and animation",
    "doc_url": "https://github.com/isubd/isubd/blob/main/docs/blender.md",
    "category": "Object",
}

import time

import bpy
import numpy as np
from bpy.app.handlers import persistent

try:  # the package bundled in the add-on's zip
    from . import isubd
except ImportError:  # loaded from the source tree, with the build's python/ on the path
    import isubd

# Per refined object (by name): the tables and what they were built from. Not saved in the
# .blend: rebuilt on load.
_state = {}
# How many tables were built (the tests count rebuilds).
stats = {"builds": 0}


def crease_to_sharpness(c):
    """Blender's BKE_subdiv_crease_to_sharpness_f: 10 c^2 (1.0 is infinitely sharp)."""
    return 10.0 * np.asarray(c, dtype=np.float64) ** 2


def _creases(me, attribute, size, kind):
    """Edge or vertex creases: the float attribute of Blender 4 ("crease_edge",
    "crease_vert"), else Blender 3's MeshEdge.crease and vertex crease layer; 0 if none."""
    out = np.zeros(size, np.float64)
    a = me.attributes.get(attribute)
    if a is not None:
        a.data.foreach_get("value", out)
    elif kind == "edge" and size and hasattr(me.edges[0], "crease"):
        me.edges.foreach_get("crease", out)
    elif kind == "vertex" and getattr(me, "vertex_creases", None):
        me.vertex_creases[0].data.foreach_get("value", out)
    return out


def _cage_arrays(cage, depsgraph):
    """The cage's evaluated mesh (modifiers, shape keys, armatures applied) as arrays:
    positions, (counts, indices), creases, corners, uv layers (values, indices), material
    indices, smooth flags."""
    ob = cage.evaluated_get(depsgraph) if depsgraph else cage
    me = ob.to_mesh()
    try:
        n, m, nl = len(me.vertices), len(me.polygons), len(me.loops)
        V = np.empty(3 * n, np.float64)
        me.vertices.foreach_get("co", V)
        counts, indices, order = _face_corners(me)
        edges = np.empty(2 * len(me.edges), np.int32)
        me.edges.foreach_get("vertices", edges)
        crease = _creases(me, "crease_edge", len(me.edges), "edge")
        vertex_crease = _creases(me, "crease_vert", n, "vertex")
        uvs = []
        for layer in me.uv_layers:
            per_loop = np.empty(2 * nl, np.float64)
            layer.data.foreach_get("uv", per_loop)
            per_loop = per_loop.reshape(-1, 2)[order]
            # One value per distinct (vertex, uv): seams, where a vertex has several, become
            # the channel's boundaries.
            key = np.column_stack([indices, per_loop])
            values, inverse = np.unique(key, axis=0, return_inverse=True)
            uvs.append((layer.name, values[:, 1:].copy(), inverse.astype(np.int32).ravel()))
        materials = np.zeros(m, np.int32)
        me.polygons.foreach_get("material_index", materials)
        smooth = np.zeros(m, bool)
        me.polygons.foreach_get("use_smooth", smooth)
    finally:
        ob.to_mesh_clear()
    e = edges.reshape(-1, 2)
    sharp = crease > 0
    creases = (e[sharp], crease_to_sharpness(crease[sharp])) if sharp.any() else None
    cv = np.nonzero(vertex_crease > 0)[0].astype(np.int32)
    corners = (cv, crease_to_sharpness(vertex_crease[cv])) if len(cv) else None
    key = (n, counts.tobytes(), indices.tobytes())  # as _cage_positions takes it
    return dict(V=V.reshape(-1, 3), F=(counts, indices), creases=creases, corners=corners,
                uvs=uvs, materials=materials, smooth=smooth, key=key)


def _face_corners(me):
    """Face sizes and the corners' vertices in face order (Blender keeps loops so, except
    transiently; they are reordered by loop_start if not)."""
    m = len(me.polygons)
    counts = np.empty(m, np.int32)
    starts = np.empty(m, np.int32)
    me.polygons.foreach_get("loop_total", counts)
    me.polygons.foreach_get("loop_start", starts)
    loops = np.empty(len(me.loops), np.int32)
    me.loops.foreach_get("vertex_index", loops)
    order = np.arange(len(loops))
    if m and not np.array_equal(starts[1:], np.cumsum(counts)[:-1]) or (m and starts[0]):
        order = np.concatenate([np.arange(s, s + c) for s, c in zip(starts, counts)])
    return counts, loops[order], order


def _cage_positions(cage, depsgraph):
    """The live path's read: the evaluated cage's positions and its topology key, without
    a mesh copy (the evaluated object's own mesh)."""
    ob = cage.evaluated_get(depsgraph) if depsgraph else cage
    # In edit mode the evaluated object's data is not the edited mesh: copy it out.
    editing = cage.mode == 'EDIT'
    me = ob.to_mesh() if editing else ob.data
    try:
        V = np.empty(3 * len(me.vertices), np.float64)
        me.vertices.foreach_get("co", V)
        counts, indices, _ = _face_corners(me)
    finally:
        if editing:
            ob.to_mesh_clear()
    return V.reshape(-1, 3), (len(V) // 3, counts.tobytes(), indices.tobytes())


def _scheme(settings):
    if settings.scheme == 'KOBBELT':
        return isubd.Kobbelt(omega=settings.omega)
    tensions = [t.strip() for t in settings.tension.split(",") if t.strip()]
    return isubd.Lagrange(arity=settings.arity, points=settings.points,
                          tensions=tensions or None)


def _topology_key(a):
    """Vertex count, face sizes and corners: what the table depends on, taken as the live
    path (_cage_positions) takes it."""
    return a["key"]


def _build(settings, a):
    """The tables of the cage: vertices (with the faces), each UV layer's, and the parent face
    of every refined face (a face-varying channel of one value per face, refined)."""
    scheme, levels = _scheme(settings), settings.levels
    kw = dict(creases=a["creases"], corners=a["corners"])
    # The vertex table carries, as its uv channel, one value per face (the face's index):
    # refined bilinearly, each refined face's corners hold its parent's index.
    counts = a["F"][0]
    ids = np.column_stack([np.arange(len(counts)), np.zeros(len(counts))]).astype(np.float64)
    face_of_corner = np.repeat(np.arange(len(counts)), counts).astype(np.int32)
    table = isubd.stencils(a["F"], scheme, levels, V=a["V"], uv=(ids, face_of_corner),
                           fvar_linear="all", **kw)
    parents = np.rint(table.uv.apply(ids)[table.uv.faces[:, 0], 0]).astype(np.int64)
    uv_tables = []
    for name, values, index in a["uvs"]:
        t = isubd.stencils(a["F"], scheme, levels, V=a["V"], uv=(values, index), **kw)
        uv_tables.append((name, t.uv, values))
    stats["builds"] += 1
    return dict(table=table, uv_tables=uv_tables, parents=parents, key=_topology_key(a))


def _fill_mesh(me, state, a):
    """The refined mesh's geometry, UV layers, material indices and smooth flags."""
    table = state["table"]
    P = table.apply(a["V"])
    faces = table.faces
    me.clear_geometry()
    me.vertices.add(len(P))
    me.vertices.foreach_set("co", P.astype(np.float32).ravel())
    me.loops.add(faces.size)
    me.loops.foreach_set("vertex_index", faces.ravel())
    me.polygons.add(len(faces))
    me.polygons.foreach_set("loop_start", np.arange(0, faces.size, 4, dtype=np.int32))
    me.polygons.foreach_set("loop_total", np.full(len(faces), 4, np.int32))
    parents = state["parents"]
    me.polygons.foreach_set("material_index", a["materials"][parents])
    me.polygons.foreach_set("use_smooth", a["smooth"][parents])
    for name, uv_table, values in state["uv_tables"]:
        layer = me.uv_layers.new(name=name)
        refined = uv_table.apply(values)
        layer.data.foreach_set("uv", refined[uv_table.faces.ravel()].astype(np.float32).ravel())
    me.update(calc_edges=True)
    me.validate(verbose=False)


def _update_positions(me, state, V):
    # In float32 throughout: Blender's coordinates are, and the table's float weights halve
    # the memory the application reads.
    P = state["table"].apply(V.astype(np.float32))
    me.vertices.foreach_set("co", P.ravel())
    me.update()


class IsubdSettings(bpy.types.PropertyGroup):
    scheme: bpy.props.EnumProperty(
        name="Scheme", items=[('KOBBELT', "Kobbelt", "Kobbelt's 4-point scheme, any topology"),
                              ('LAGRANGE', "Lagrange", "the (2N+4)-point n-ary schemes")],
        default='KOBBELT')
    levels: bpy.props.IntProperty(name="Levels", default=2, min=1, max=6)
    omega: bpy.props.FloatProperty(name="Omega", default=1.0, min=0.0, max=8.0,
                                   description="Kobbelt's tension (1: the 4-point scheme)")
    arity: bpy.props.IntProperty(name="Arity", default=2, min=2, max=8)
    points: bpy.props.IntProperty(name="Points", default=4, min=4, max=4,
                                  description="2N+4 (4 on meshes of any topology)")
    tension: bpy.props.StringProperty(name="Tension", default="",
                                      description="A_s, comma-separated (p/q); empty: Lagrange")
    live: bpy.props.BoolProperty(name="Live", default=True,
                                 description="Follow the cage's edits and animation")
    cage: bpy.props.PointerProperty(name="Cage", type=bpy.types.Object)
    last_update_ms: bpy.props.FloatProperty(name="Last update (ms)", default=0.0)


def _copy_settings(src, dst):
    for k in ("scheme", "levels", "omega", "arity", "points", "tension", "live"):
        setattr(dst, k, getattr(src, k))


class OBJECT_OT_isubd_subdivide(bpy.types.Operator):
    """Refine the active mesh with an interpolatory scheme into a new object <name>.isubd"""
    bl_idname = "object.isubd_subdivide"
    bl_label = "Interpolatory Subdivision"
    bl_options = {'REGISTER', 'UNDO'}

    scheme: IsubdSettings.__annotations__["scheme"]
    levels: IsubdSettings.__annotations__["levels"]
    omega: IsubdSettings.__annotations__["omega"]
    arity: IsubdSettings.__annotations__["arity"]
    points: IsubdSettings.__annotations__["points"]
    tension: IsubdSettings.__annotations__["tension"]
    live: IsubdSettings.__annotations__["live"]

    @classmethod
    def poll(cls, context):
        ob = context.active_object
        return ob is not None and ob.type == 'MESH'

    def execute(self, context):
        cage = context.active_object
        try:
            ob = create_refined(cage, self, context.evaluated_depsgraph_get())
        except (ValueError, MemoryError) as e:
            self.report({'ERROR'}, f"isubd: {cage.name}: {e}")
            return {'CANCELLED'}
        self.report({'INFO'}, f"isubd: {ob.name}: {len(ob.data.vertices)} vertices")
        return {'FINISHED'}


def create_refined(cage, settings, depsgraph=None):
    """The refined object <cage>.isubd (created, or rebuilt if it exists); raises ValueError
    or MemoryError with the library's one-line reason, creating nothing."""
    a = _cage_arrays(cage, depsgraph)
    start = time.perf_counter()
    state = _build(settings, a)  # may raise: nothing is created yet
    name = cage.name + ".isubd"
    ob = bpy.data.objects.get(name)
    if ob is None or ob.type != 'MESH':
        me = bpy.data.meshes.new(name)
        ob = bpy.data.objects.new(name, me)
        for collection in cage.users_collection:
            collection.objects.link(ob)
    me = ob.data
    me.materials.clear()  # first: clearing the slots resets the faces' material indices
    for material in cage.data.materials:
        me.materials.append(material)
    _fill_mesh(me, state, a)
    # The evaluated object's matrix: the original's is stale until the next update.
    ob.matrix_world = (cage.evaluated_get(depsgraph) if depsgraph else cage).matrix_world.copy()
    _copy_settings(settings, ob.isubd)
    ob.isubd.cage = cage
    ob.isubd.last_update_ms = 1e3 * (time.perf_counter() - start)
    state["V"] = a["V"]
    _state[ob.name] = state
    return ob


def update_live(depsgraph=None):
    """Re-applies each live refined object's table to its cage's evaluated positions; a
    topology change rebuilds the table once."""
    for ob in list(bpy.data.objects):
        settings = getattr(ob, "isubd", None)
        if settings is None or not settings.live or settings.cage is None:
            continue
        cage = settings.cage
        state = _state.get(ob.name)
        V, key = _cage_positions(cage, depsgraph)
        if key[0] == 0:
            continue  # nothing to refine (a cage emptied, or not readable in this state)
        if state is not None and state["key"] == key:
            if np.array_equal(state["V"], V):
                continue  # this update was ours (or changed nothing the table reads)
            start = time.perf_counter()
            _update_positions(ob.data, state, V)
            state["V"] = V
            settings.last_update_ms = 1e3 * (time.perf_counter() - start)
        else:
            try:
                create_refined(cage, settings, depsgraph)
            except (ValueError, MemoryError) as e:
                print(f"isubd: {cage.name}: {e}")


_updating = False


@persistent
def _on_depsgraph_update(scene, depsgraph):
    global _updating
    if _updating:
        return
    _updating = True
    try:
        update_live(depsgraph)
    finally:
        _updating = False


@persistent
def _on_frame_change(scene, depsgraph=None):
    _on_depsgraph_update(scene, depsgraph or bpy.context.evaluated_depsgraph_get())


@persistent
def _on_load(_):
    _state.clear()
    update_live(bpy.context.evaluated_depsgraph_get())


class OBJECT_PT_isubd(bpy.types.Panel):
    bl_label = "isubd"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "object"

    @classmethod
    def poll(cls, context):
        ob = context.object
        return ob is not None and ob.type == 'MESH' and ob.isubd.cage is not None

    def draw(self, context):
        s = context.object.isubd
        layout = self.layout
        layout.label(text=f"Cage: {s.cage.name}")
        layout.prop(s, "scheme")
        layout.prop(s, "levels")
        layout.prop(s, "live")
        state = _state.get(context.object.name)
        if state is not None:
            t = state["table"]
            layout.label(text=f"Table: {t.num_stencils} stencils, {t.matrix.nnz} weights")
        layout.label(text=f"Last update: {s.last_update_ms:.1f} ms")


def _menu(self, context):
    self.layout.operator(OBJECT_OT_isubd_subdivide.bl_idname)


_classes = (IsubdSettings, OBJECT_OT_isubd_subdivide, OBJECT_PT_isubd)


def register():
    for c in _classes:
        bpy.utils.register_class(c)
    bpy.types.Object.isubd = bpy.props.PointerProperty(type=IsubdSettings)
    bpy.types.VIEW3D_MT_object.append(_menu)
    bpy.app.handlers.depsgraph_update_post.append(_on_depsgraph_update)
    bpy.app.handlers.frame_change_post.append(_on_frame_change)
    bpy.app.handlers.load_post.append(_on_load)


def unregister():
    for handlers, f in ((bpy.app.handlers.depsgraph_update_post, _on_depsgraph_update),
                        (bpy.app.handlers.frame_change_post, _on_frame_change),
                        (bpy.app.handlers.load_post, _on_load)):
        if f in handlers:
            handlers.remove(f)
    bpy.types.VIEW3D_MT_object.remove(_menu)
    del bpy.types.Object.isubd
    for c in reversed(_classes):
        bpy.utils.unregister_class(c)
    _state.clear()
