"""The JSON form of a stencil table (`isubd stencils --format json`) against its schema,
docs/stencil-table.schema.json: every variant the exporter writes validates, copies with a real
mistake do not, and the JSON agrees with what is known without it (`isubd refine`'s output,
the input's topology hashed as docs/stencil-format.md says). Needs only the CLI and jsonschema
(python3-jsonschema), not the compiled package."""

import copy
import json
import os
import pathlib
import subprocess

import jsonschema
import numpy as np
import pytest

CLI = os.environ.get("ISUBD_CLI", "isubd")
ASSETS = pathlib.Path(os.environ.get("ISUBD_ASSETS", pathlib.Path(__file__).parents[2] / "assets"))
SCHEMA_PATH = pathlib.Path(__file__).parents[2] / "docs" / "stencil-table.schema.json"
SCHEMA = json.loads(SCHEMA_PATH.read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)

KOBBELT = ["--scheme", "kobbelt"]
# (asset, options refine takes too, options of the table alone): every layout and precision,
# with and without a uv channel, both schemes, quads, triangles, mixed polygons, a pinch.
VARIANTS = [
    ("cube.obj", KOBBELT + ["--levels", "2"], []),
    ("cube.obj", KOBBELT + ["--levels", "2"], ["--precision", "double"]),
    ("uv-seam.obj", KOBBELT + ["--levels", "2"], []),
    ("uv-seam.obj", KOBBELT + ["--levels", "2"], ["--per-level", "--precision", "double"]),
    ("uv-seam.obj", ["--scheme", "lagrange", "--levels", "1", "--fvar-linear", "all"],
     ["--per-level"]),
    ("grid-open.obj", ["--scheme", "lagrange", "--arity", "3", "--tension=-1/18",
                       "--tension=-1/18", "--ends", "polynomial", "--levels", "1"],
     ["--precision", "double"]),
    ("grid-open.obj", ["--scheme", "lagrange", "--arity", "2x3", "--points", "4x6",
                       "--levels", "1"], ["--per-level"]),
    ("icosphere.obj", KOBBELT + ["--levels", "1"], ["--precision", "double"]),
    ("prism-mixed.obj", KOBBELT + ["--levels", "2", "--split", "linear"], ["--per-level"]),
    ("pinched-cubes.obj", KOBBELT + ["--levels", "1"], ["--per-level", "--precision", "double"]),
    ("creased-grid.obj", KOBBELT + ["--omega", "1/2", "--levels", "1"], []),
]


def cli(*args):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, check=True)


def export(path, asset, options, table_options=()):
    cli("stencils", ASSETS / asset, *options, *table_options, "--format", "json", "-o", path)
    return json.loads(path.read_text())


def obj_vertices_and_faces(path):
    """The v, vt and f (v or v/vt) lines of an OBJ, read here, not by isubd: positions,
    texture coordinates, faces' vertex indices, faces' texture indices (0-based)."""
    rows = {"v": [], "vt": [], "f": [], "ft": []}
    for line in pathlib.Path(path).read_text().splitlines():
        key, *fields = line.split() or [""]
        if key in ("v", "vt"):
            rows[key].append([float(x) for x in fields[:3 if key == "v" else 2]])
        elif key == "f":
            corners = [c.split("/") for c in fields]
            rows["f"].append([int(c[0]) - 1 for c in corners])
            if len(corners[0]) > 1 and corners[0][1]:
                rows["ft"].append([int(c[1]) - 1 for c in corners])
    return rows


def fnv1a64(numbers):
    """FNV-1a 64 over u32 little-endian numbers, as 16 hex digits (docs/stencil-format.md)."""
    h = 14695981039346656037
    for byte in np.asarray(numbers, dtype="<u4").tobytes():
        h = ((h ^ byte) * 1099511628211) % 2**64
    return f"{h:016x}"


def evaluate(table, control):
    """Every stencil's value, in stencil order: source i below len(control) is control value
    i, from there on the earlier stencil i - len(control). Returns control values then
    stencils, so that a source indexes the result."""
    n = len(control)
    values = np.vstack([control, np.zeros((len(table["stencils"]), control.shape[1]))])
    for s, stencil in enumerate(table["stencils"]):
        values[n + s] = np.array(stencil["weights"]) @ values[stencil["sources"]]
    return values


def check_table(table, num_control, factorized, precision):
    """The facts of the format the schema cannot state: ranges cover the stencils in order,
    sources lie below their limit, weights sum to 1."""
    ranges = [(r["begin"], r["end"]) for r in table["levels"]]
    assert ranges[0][0] == 0 and ranges[-1][1] == len(table["stencils"])
    assert all(b0 < e0 == b1 for (b0, e0), (b1, _) in zip(ranges, ranges[1:]))
    for s, stencil in enumerate(table["stencils"]):
        assert len(stencil["sources"]) == len(stencil["weights"])
        assert max(stencil["sources"]) < num_control + (0 if factorized else s)
    sums = np.array([np.sum(np.array(st["weights"], dtype=np.float64)) for st in table["stencils"]])
    # Within the rounding of the weights' precision (docs/stencil-format.md, Weights).
    np.testing.assert_allclose(sums, 1.0, rtol=0, atol=1e-12 if precision == "double" else 1e-6)


def corners_of(values, num_control, table, faces):
    """The value at each face corner: faces index the last level range."""
    begin, end = table["levels"][-1]["begin"], table["levels"][-1]["end"]
    return values[num_control + begin:num_control + end][np.array(faces)]


def test_schema_is_a_valid_draft_2020_12_schema_and_describes_every_field():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)

    def undescribed(node, where):
        for name, sub in node.get("properties", {}).items():
            if "description" not in sub:
                yield f"{where}.{name}"
        for key in ("$defs", "properties"):
            for name, sub in node.get(key, {}).items():
                yield from undescribed(sub, f"{where}.{name}")
        if isinstance(node.get("items"), dict):
            yield from undescribed(node["items"], where + "[]")

    assert not list(undescribed(SCHEMA, "$"))


def test_topology_hash_as_the_format_page_gives_it():
    # The page's example: one quad over 4 vertices.
    assert fnv1a64([4, 1, 4, 0, 1, 2, 3]) == "722a02afd6881e34"


@pytest.mark.parametrize("asset,options,table_options", VARIANTS,
                         ids=[f"{a}-{o[1]}-{'-'.join(t) or 'factorized'}" for a, o, t in VARIANTS])
def test_export_validates_and_agrees_with_refine(tmp_path, asset, options, table_options):
    doc = export(tmp_path / "t.json", asset, options, table_options)
    errors = sorted(VALIDATOR.iter_errors(doc), key=lambda e: list(e.absolute_path))
    assert not errors, [f"{list(e.absolute_path)}: {e.message}"[:200] for e in errors[:3]]

    cli("refine", ASSETS / asset, *options, "-o", tmp_path / "r.obj")
    control = obj_vertices_and_faces(ASSETS / asset)
    refined = obj_vertices_and_faces(tmp_path / "r.obj")
    per_level, double = "--per-level" in table_options, "double" in table_options
    meta = doc["metadata"]
    assert meta["input"] == asset and meta["levels"] == int(options[options.index("--levels") + 1])
    assert meta["layout"] == ("per-level" if per_level else "factorized")
    assert doc["precision"] == ("double" if double else "float")
    assert doc["factorized"] == (not per_level)
    n = len(control["v"])
    assert doc["num_control_vertices"] == meta["control_vertices"] == n
    faces = control["f"]
    assert meta["topology_hash"] == fnv1a64(
        [n, len(faces), *map(len, faces), *(v for f in faces for v in f)])
    check_table(doc, n, doc["factorized"], doc["precision"])

    # The refined mesh: as many faces, as many vertices used, the same corners.
    assert len(doc["faces"]) == len(refined["f"])
    used = {v for f in doc["faces"] for v in f}
    assert len(used) == len(refined["v"])  # a per-level table may hold one no face uses
    if doc["factorized"]:
        assert len(doc["stencils"]) == len(refined["v"])
    atol = 1e-12 if double else 2e-6  # refine works in doubles
    np.testing.assert_allclose(
        corners_of(evaluate(doc, np.array(control["v"])), n, doc, doc["faces"]),
        np.array(refined["v"])[np.array(refined["f"])], rtol=0, atol=atol)

    if not control["vt"]:
        assert doc["channels"] == [] and "uv_topology_hash" not in meta
        return
    (uv,) = doc["channels"]
    m = len(control["vt"])
    assert uv["name"] == "uv" and uv["num_control_values"] == m
    assert meta["uv_topology_hash"] == fnv1a64(
        [m, sum(map(len, control["ft"])), *(t for f in control["ft"] for t in f)])
    check_table(uv, m, doc["factorized"], doc["precision"])
    assert len(uv["face_values"]) == len(doc["faces"])
    np.testing.assert_allclose(
        corners_of(evaluate(uv, np.array(control["vt"])), m, uv, uv["face_values"]),
        np.array(refined["vt"])[np.array(refined["ft"])], rtol=0, atol=atol)


@pytest.fixture(scope="module")
def uv_table(tmp_path_factory):
    """A factorized table with a uv channel: every key the writer emits."""
    path = tmp_path_factory.mktemp("schema") / "t.json"
    return export(path, "uv-seam.obj", KOBBELT + ["--levels", "1"])


def drop(key):
    return lambda d: d.pop(key)


def set_at(value, *path):
    def mutate(d):
        for key in path[:-1]:
            d = d[key]
        d[path[-1]] = value
    return mutate


MISTAKES = {
    "no stencils": drop("stencils"),
    "no channels": drop("channels"),
    "no metadata hash": lambda d: d["metadata"].pop("topology_hash"),
    "no weights in a stencil": lambda d: d["stencils"][3].pop("weights"),
    "count as a string": set_at("9", "num_control_vertices"),
    "fractional source": set_at([0.5], "stencils", 2, "sources"),
    "weight as a string": set_at(["1"], "stencils", 0, "weights"),
    "negative source": set_at([-1], "stencils", 0, "sources"),
    "negative level begin": set_at(-1, "levels", 0, "begin"),
    "negative face value": set_at([0, 1, -2, 3], "channels", 0, "face_values", 0),
    "triangle face": set_at([0, 1, 2], "faces", 0),
    "empty stencil": set_at({"sources": [], "weights": []}, "stencils", 1),
    "unknown top key": set_at(1, "num_stencils"),
    "unknown stencil key": set_at(0, "stencils", 0, "level"),
    "unknown metadata key": set_at("x", "metadata", "path"),
    "unknown parameter": set_at("2", "metadata", "parameters", "degree"),
    "unknown channel key": set_at("float", "channels", 0, "precision"),
    "version 1": set_at(1, "version"),
    "other format": set_at("opensubdiv", "format"),
    "precision half": set_at("half", "precision"),
    "levels 0": set_at(0, "metadata", "levels"),
    "short hash": set_at("722a02af", "metadata", "topology_hash"),
    "upper-case hash": set_at("722A02AFD6881E34", "metadata", "uv_topology_hash"),
    "unknown scheme": set_at("catmark", "metadata", "scheme"),
    "channel name with a space": set_at("u v", "channels", 0, "name"),
    "faces but no face values": lambda d: d["channels"][0].pop("face_values"),
    "face values but no faces": drop("faces"),
    "layout not the table's": set_at("per-level", "metadata", "layout"),
}


def test_the_export_used_for_mistakes_is_valid(uv_table):
    VALIDATOR.validate(uv_table)
    assert uv_table["channels"] and uv_table["faces"] and "uv_topology_hash" in uv_table["metadata"]


@pytest.mark.parametrize("mistake", MISTAKES)
def test_a_mistake_fails_validation(uv_table, mistake):
    doc = copy.deepcopy(uv_table)
    MISTAKES[mistake](doc)
    assert not VALIDATOR.is_valid(doc), f"{mistake}: accepted"
