"""The Python package against the command line (an independent path through files), against
itself across its paths (matrix, apply, refine), and under bad input. Run by ctest
(Python.pytest) with PYTHONPATH at the build's python/ and ISUBD_CLI, ISUBD_ASSETS set."""

import fractions
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest
import scipy.sparse

import isubd

CLI = os.environ.get("ISUBD_CLI", "isubd")
ASSETS = pathlib.Path(os.environ.get("ISUBD_ASSETS", pathlib.Path(__file__).parents[2] / "assets"))


def read_obj(path):
    """v, vt, f (v or v/vt), t crease/corner/hole: what the assets use, read independently of
    isubd's reader. Returns V, faces, uv values, uv faces, creases, corners, holes."""
    V, vt, faces, uvf, creases, corners, holes = [], [], [], [], [], [], []
    normals = []
    for line in pathlib.Path(path).read_text().splitlines():
        w = line.split()
        if not w or w[0].startswith("#"):
            continue
        if w[0] == "v":
            V.append([float(x) for x in w[1:4]])
        elif w[0] == "vn":
            normals.append([float(x) for x in w[1:4]])
        elif w[0] == "vt":
            vt.append([float(x) for x in w[1:3]])
        elif w[0] == "f":
            faces.append([int(c.split("/")[0]) - 1 for c in w[1:]])
            if "/" in w[1] and w[1].split("/")[1]:
                uvf.append([int(c.split("/")[1]) - 1 for c in w[1:]])
        elif w[0] == "t":
            ni, nf, _ = (int(x) for x in w[2].split("/"))
            ints = [int(x) for x in w[3:3 + ni]]
            floats = [float(x) for x in w[3 + ni:3 + ni + nf]]
            if w[1] == "crease":
                for k in range(0, ni, 2):
                    creases.append((ints[k], ints[k + 1], floats[min(k // 2, nf - 1)]))
            elif w[1] == "corner":
                for k, v in enumerate(ints):
                    corners.append((v, floats[min(k, nf - 1)]))
            elif w[1] == "hole":
                holes.extend(ints)
    return dict(V=np.array(V), F=faces, uv=np.array(vt) if vt else None,
                uvF=uvf if uvf else None, creases=creases, corners=corners, holes=holes,
                normals=np.array(normals) if normals else None)


def cli(*args, check=True):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, check=check)


def kwargs_of(mesh):
    k = {}
    if mesh["creases"]:
        c = np.array(mesh["creases"])
        k["creases"] = (c[:, :2].astype(np.int32), c[:, 2])
    if mesh["corners"]:
        c = np.array(mesh["corners"])
        k["corners"] = (c[:, 0].astype(np.int32), c[:, 1])
    if mesh["holes"]:
        k["holes"] = mesh["holes"]
    if mesh["uv"] is not None:
        k["uv"] = (mesh["uv"], mesh["uvF"])
    return k


CASES = [
    ("cube.obj", isubd.Kobbelt(), ["--scheme", "kobbelt"], 2),
    ("prism-mixed.obj", isubd.Kobbelt(), ["--scheme", "kobbelt"], 2),
    ("closed-valences.obj", isubd.Lagrange(), ["--scheme", "lagrange"], 2),
    ("closed-valences.obj", isubd.Lagrange(arity=3), ["--scheme", "lagrange", "--arity", "3"], 1),
    ("creased-grid.obj", isubd.Kobbelt(omega=fractions.Fraction(1, 2)),
     ["--scheme", "kobbelt", "--omega", "1/2"], 2),
    ("hole.obj", isubd.Kobbelt(), ["--scheme", "kobbelt"], 2),
    ("uv-seam.obj", isubd.Kobbelt(), ["--scheme", "kobbelt"], 2),
    ("semisharp-creases.obj", isubd.Kobbelt(), ["--scheme", "kobbelt"], 2),
]


@pytest.mark.parametrize("asset,scheme,flags,levels", CASES,
                         ids=[f"{c[0]}-{c[2][1]}-{c[3]}" for c in CASES])
def test_refine_equals_the_cli(tmp_path, asset, scheme, flags, levels):
    mesh = read_obj(ASSETS / asset)
    out = tmp_path / "out.obj"
    cli("refine", ASSETS / asset, *flags, "--levels", levels, "-o", out)
    expected = read_obj(out)
    r = isubd.refine(mesh["V"], mesh["F"], scheme, levels, **kwargs_of(mesh))
    # The same rules on the same doubles, written with round-trip precision: equal.
    np.testing.assert_array_equal(r.V, expected["V"])
    np.testing.assert_array_equal(r.F, np.array(expected["F"]))
    if mesh["uv"] is not None:
        np.testing.assert_allclose(r.uv, expected["uv"], rtol=0, atol=1e-15)
        np.testing.assert_array_equal(r.uv_indices, np.array(expected["uvF"]))


def test_normals_equal_the_cli(tmp_path):
    mesh = read_obj(ASSETS / "closed-valences.obj")
    out = tmp_path / "out.obj"
    cli("refine", ASSETS / "closed-valences.obj", "--scheme", "kobbelt", "--levels", 2,
        "--normals", "-o", out)
    r = isubd.refine(mesh["V"], mesh["F"], isubd.Kobbelt(), 2, normals=True)
    np.testing.assert_allclose(r.normals, read_obj(out)["normals"], rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(r.normals, axis=1), 1.0, atol=1e-12)


def test_faces_as_arrays_lists_and_counts_agree():
    mesh = read_obj(ASSETS / "prism-mixed.obj")
    counts = [len(f) for f in mesh["F"]]
    flat = [v for f in mesh["F"] for v in f]
    a = isubd.refine(mesh["V"], mesh["F"], isubd.Kobbelt(), 1)
    b = isubd.refine(mesh["V"], (np.array(counts), np.array(flat)), isubd.Kobbelt(), 1)
    np.testing.assert_array_equal(a.V, b.V)
    cube = read_obj(ASSETS / "cube.obj")
    c = isubd.refine(cube["V"], np.array(cube["F"]), isubd.Kobbelt(), 1)
    d = isubd.refine(cube["V"], cube["F"], isubd.Kobbelt(), 1)
    np.testing.assert_array_equal(c.V, d.V)


@pytest.mark.parametrize("asset,scheme,levels", [
    ("closed-valences.obj", isubd.Kobbelt(), 2),
    ("prism-mixed.obj", isubd.Kobbelt(), 3),
    ("closed-valences.obj", isubd.Lagrange(arity=3), 1),
])
def test_matrix_times_V_equals_refine(asset, scheme, levels):
    mesh = read_obj(ASSETS / asset)
    t = isubd.stencils(mesh["F"], scheme, levels)
    assert isinstance(t.matrix, scipy.sparse.csr_matrix)
    assert t.matrix.shape == (t.num_stencils, len(mesh["V"]))
    r = isubd.refine(mesh["V"], mesh["F"], scheme, levels)
    np.testing.assert_allclose(t.matrix @ mesh["V"], r.V, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(t.faces, r.F)
    # Interpolatory and affine: rows sum to 1, the control points are rows of the identity.
    np.testing.assert_allclose(np.asarray(t.matrix.sum(axis=1)).ravel(), 1.0, atol=1e-12)


def test_apply_on_frames_equals_refine_per_frame():
    mesh = read_obj(ASSETS / "closed-valences.obj")
    rng = np.random.default_rng(7)
    frames = np.stack([mesh["V"] + 0.05 * rng.standard_normal(mesh["V"].shape)
                       for _ in range(3)])
    t = isubd.stencils(mesh["F"], isubd.Kobbelt(), 2)
    out = t.apply(frames)
    assert out.shape == (3, t.num_stencils, 3) and out.dtype == np.float64
    for k in range(3):
        r = isubd.refine(frames[k], mesh["F"], isubd.Kobbelt(), 2)
        np.testing.assert_allclose(out[k], r.V, rtol=0, atol=1e-12)
    single = t.apply(frames.astype(np.float32))
    assert single.dtype == np.float32
    np.testing.assert_allclose(single, out, rtol=0, atol=1e-5)
    # Any width: colours (d = 4), scalars (d = 1).
    rgba = rng.random((len(mesh["V"]), 4))
    np.testing.assert_allclose(t.apply(rgba), t.matrix @ rgba, atol=1e-12)
    np.testing.assert_allclose(t.apply(rgba[:, :1]), t.matrix @ rgba[:, :1], atol=1e-12)


def test_a_table_saved_from_python_is_read_by_the_cli_and_back(tmp_path):
    asset = ASSETS / "uv-seam.obj"
    mesh = read_obj(asset)
    t = isubd.stencils(mesh["F"], isubd.Kobbelt(), 2, **kwargs_of(mesh))  # a crease and uvs
    assert t.uv is not None
    path = tmp_path / "py.isst"
    t.save(path)
    out = tmp_path / "applied.obj"
    cli("apply", path, asset, "-o", out)
    applied = read_obj(out)
    np.testing.assert_allclose(applied["V"], t.apply(mesh["V"].astype(np.float32)),
                               rtol=0, atol=1e-6)
    np.testing.assert_allclose(applied["uv"], t.uv.apply(mesh["uv"].astype(np.float32)),
                               rtol=0, atol=1e-6)
    np.testing.assert_array_equal(np.array(applied["F"]), t.faces)
    # The reverse: the CLI's table loaded in Python, both layouts and precisions.
    for extra in ([], ["--per-level", "--precision", "double"]):
        cli_table = tmp_path / "cli.isst"
        cli("stencils", asset, "--scheme", "kobbelt", "--levels", 2, *extra, "-o", cli_table)
        loaded = isubd.load(cli_table)
        got = loaded.apply(mesh["V"].astype(np.float32))
        np.testing.assert_allclose(got, applied["V"], rtol=0, atol=1e-5)
        np.testing.assert_array_equal(loaded.faces, t.faces)
        assert loaded.metadata["scheme"] == "kobbelt"
    assert t.metadata["topology_hash"] == isubd.load(path).metadata["topology_hash"]


@pytest.mark.parametrize("arity,points,tensions", [(2, 4, None), (3, 4, None), (2, 6, None),
                                                   (3, 4, ["1/20", "1/20"]), (4, 6, None)])
def test_masks_equal_the_cli_json(arity, points, tensions):
    args = ["mask", "--arity", arity, "--points", points, "--format", "json"]
    for t in tensions or []:
        args += ["--tension", t]
    expected = json.loads(cli(*args).stdout)
    got = isubd.mask(arity, points, tensions=[fractions.Fraction(t) for t in tensions or []])
    # Fractions back to the CLI's strings: the same exact values.
    text = lambda f: str(f.numerator) if f.denominator == 1 else f"{f.numerator}/{f.denominator}"
    got["tensions"] = [text(f) for f in got["tensions"]]
    got["vertex_parameter"] = text(got["vertex_parameter"])
    for rule in got["rules"]:
        rule["weights"] = [text(w) for w in rule["weights"]]
    got["support"] = list(got["support"])
    assert got == expected
    if arity == 2 and points == 4 and not tensions:
        assert isubd.mask(2, 4)["rules"][1]["weights"] == [fractions.Fraction(k, 16)
                                                          for k in (-1, 9, 9, -1)]


QUAD = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)


@pytest.mark.parametrize("call,error,words", [
    (lambda: isubd.refine(QUAD, [[0, 1, 2, 3]], isubd.Kobbelt(), 0), ValueError, "levels 0"),
    (lambda: isubd.refine(QUAD, [[0, 1, 2, 9]], isubd.Kobbelt(), 1), ValueError, "vertex 9"),
    (lambda: isubd.refine(QUAD, [[0, 1, 2, -1]], isubd.Kobbelt(), 1), ValueError, "vertex -1"),
    (lambda: isubd.refine(QUAD[:, :2], [[0, 1, 2, 3]], isubd.Kobbelt(), 1), ValueError, "(n, 3)"),
    (lambda: isubd.refine(QUAD.astype(str), [[0, 1, 2, 3]], isubd.Kobbelt(), 1), ValueError,
     "numbers"),
    (lambda: isubd.refine(np.where(QUAD == 1, np.nan, QUAD), [[0, 1, 2, 3]], isubd.Kobbelt(), 1),
     ValueError, "not finite"),
    (lambda: isubd.refine(QUAD, np.array([[0.0, 1, 2, 3]]), isubd.Kobbelt(), 1), ValueError,
     "integers"),
    (lambda: isubd.refine(QUAD, [[0, 1]], isubd.Kobbelt(), 1), ValueError, "at least 3"),
    (lambda: isubd.refine(QUAD, [[0, 1, 2, 3]], "kobbelt", 1), ValueError, "scheme"),
    (lambda: isubd.Lagrange(arity=1), ValueError, "arity 1"),
    (lambda: isubd.Lagrange(arity=3, tensions=["1/20"]), ValueError, "tensions"),
    (lambda: isubd.Lagrange(arity=(2, 3), points=(4, 5)), ValueError, "points"),
    (lambda: isubd.Kobbelt(omega="x"), ValueError, "omega"),
    (lambda: isubd.refine(QUAD, [[0, 1, 2, 3]], isubd.Kobbelt(), 40), ValueError, "at most"),
    (lambda: isubd.refine(QUAD, [[0, 1, 2, 3]], isubd.Kobbelt(), 14, memory_limit_gib=0.01),
     MemoryError, "memory"),
    (lambda: isubd.refine(QUAD, [[0, 1, 2, 3]], isubd.Kobbelt(), 1,
                          creases=(np.array([[0, 7]]), 2.0)), ValueError, "crease 0"),
    (lambda: isubd.refine(QUAD, [[0, 1, 2, 3]], isubd.Kobbelt(), 1, holes=[3]), ValueError,
     "hole 0"),
    (lambda: isubd.refine(QUAD, [[0, 1, 2, 3]], isubd.Kobbelt(), 1, split="cubic"), ValueError,
     "split"),
    (lambda: isubd.refine(QUAD, [[0, 1, 2, 3]], isubd.Kobbelt(), 1,
                          uv=(np.zeros((4, 2)), [[0, 1, 2, 5]])), ValueError, "uv index"),
    (lambda: isubd.stencils([[0, 1, 2, 3]], isubd.Kobbelt(), 1).apply(np.zeros((5, 3))),
     ValueError, "5 rows"),
    (lambda: isubd.stencils([[0, 1, 2, 3]], isubd.Kobbelt(), 1).apply(np.zeros((4, 3), int)),
     ValueError, "float32 or float64"),
    (lambda: isubd.stencils([[0, 1, 2, 3]], isubd.Kobbelt(), 1).apply(np.full((4, 3), np.inf)),
     ValueError, "not finite"),
    (lambda: isubd.load("/nonexistent/table.isst"), ValueError, "table.isst"),
    (lambda: isubd.mask(1, 4), ValueError, "arity"),
    (lambda: isubd.analyze(arity=2, points=4, max_steps=0), ValueError, "max_steps 0"),
    (lambda: isubd.analyze(isubd.Kobbelt(), valences=[2]), ValueError, "valences 2"),
    # Never an argument dropped: what the chosen analysis does not read is refused.
    (lambda: isubd.analyze(isubd.Kobbelt(), arity=3), ValueError, "give them to the scheme"),
    (lambda: isubd.analyze(arity=3, order=2), ValueError,
     "order= is not read by the analysis of a curve scheme"),
    (lambda: isubd.analyze(isubd.Kobbelt(), scan_tension=True), ValueError,
     "scan_tension= is not read by the spectra at irregular vertices"),
    (lambda: isubd.analyze(isubd.Kobbelt(), max_steps=8), ValueError,
     "max_steps= is not read by the spectra"),
    (lambda: isubd.analyze(arity=2, scan_tension=True, tensions=["1/20"]), ValueError,
     "tensions= is not read by the tension scan"),
    (lambda: isubd.mask(2, 5), ValueError, "points"),
])
def test_bad_input_raises_with_one_line(call, error, words):
    with pytest.raises(error) as e:
        call()
    assert words in str(e.value) and "\n" not in str(e.value)


def test_the_compiled_core_refuses_arrays_that_disagree():
    # _isubd._Mesh is private, but reachable: arrays of inconsistent shapes raise ValueError
    # instead of being read past their ends.
    i32 = lambda *a: np.array(a, dtype=np.int32)
    f64 = lambda *a: np.array(a, dtype=np.float64)
    V, counts, idx = np.zeros((4, 3)), i32(4), i32(0, 1, 2, 3)
    none_i, none_f = np.zeros(0, np.int32), np.zeros(0)
    pairs0 = np.zeros((0, 2), np.int32)
    cases = [
        (V, counts, idx, i32(0, 1), f64(2.0, 2.0, 2.0), none_i, none_f, none_i,
         np.zeros((0, 2)), none_i, "creases"),  # pairs not (k, 2)
        (V, counts, idx, np.array([[0, 1]], np.int32), f64(1.0, 2.0), none_i, none_f, none_i,
         np.zeros((0, 2)), none_i, "creases"),  # k pairs, k + 1 sharpness values
        (V, counts, idx, pairs0, none_f, i32(0), f64(1.0, 2.0), none_i, np.zeros((0, 2)),
         none_i, "corners"),  # corners and sharpness differ
        (V, counts, idx, pairs0, none_f, none_i, none_f, none_i, f64(0.5, 0.5, 0.5),
         i32(0, 0, 0, 0), "uv values"),  # uv values not (u, 2)
    ]
    for *args, words in cases:
        with pytest.raises(ValueError, match=words):
            isubd._isubd.refine(isubd._isubd._Mesh(*args), isubd.Kobbelt()._options(), 1,
                                "none", "smooth", False, 0.0)


def test_survives_random_malformed_input():
    # A seeded fuzz loop: shapes, dtypes, indices, tags and levels drawn at random; every
    # call either returns or raises ValueError/MemoryError (a crash would end the test run).
    rng = np.random.default_rng(2026)
    ok = 0
    for _ in range(2000):
        n = int(rng.integers(0, 7))
        V = rng.standard_normal((n, int(rng.choice([2, 3, 3, 3]))))
        if rng.random() < 0.1 and V.size:
            V.flat[0] = np.nan
        m = int(rng.integers(0, 4))
        F = [list(rng.integers(-1, n + 1, size=int(rng.integers(1, 6)))) for _ in range(m)]
        kwargs = {}
        if rng.random() < 0.3:
            kwargs["creases"] = (rng.integers(-1, n + 1, size=(2, 2)), rng.random() * 5)
        if rng.random() < 0.2:
            kwargs["holes"] = list(rng.integers(-1, m + 1, size=1))
        levels = int(rng.choice([-1, 0, 1, 1, 2, 99]))
        kobbelt, arity = rng.random() < 0.6, int(rng.integers(1, 4))
        try:
            scheme = isubd.Kobbelt() if kobbelt else isubd.Lagrange(arity=arity)
            isubd.refine(V, F, scheme, levels, **kwargs)
            ok += 1
        except (ValueError, MemoryError):
            pass
    assert ok > 0  # some draws are valid meshes


def test_the_worked_example_fits_better_than_the_cage(capsys):
    # docs/python.md's example: least squares through .matrix lowers the refined surface's
    # distance from the sphere (rms 0.0045 with the cage on the sphere, 0.0025 fitted).
    import importlib.util
    path = pathlib.Path(__file__).parents[1] / "examples" / "fit_and_animate.py"
    spec = importlib.util.spec_from_file_location("fit_and_animate", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    import sys
    argv, sys.argv = sys.argv, [str(path), str(ASSETS / "icosphere.obj")]
    try:
        after = example.main()
    finally:
        sys.argv = argv
    assert np.sqrt(np.mean((after - 1) ** 2)) < 0.003
    assert "24 frames of 3842 refined vertices" in capsys.readouterr().out


@pytest.mark.parametrize("asset,scheme,levels", [
    ("closed-valences.obj", isubd.Kobbelt(), 2),
    ("creased-grid.obj", isubd.Kobbelt(), 2),
    ("closed-valences.obj", isubd.Lagrange(arity=3), 1),
])
def test_limit_table_gives_refines_points_and_normals(asset, scheme, levels):
    mesh = read_obj(ASSETS / asset)
    k = kwargs_of(mesh)
    t = isubd.stencils(mesh["F"], scheme, levels, limit=True, **k)
    r = isubd.refine(mesh["V"], mesh["F"], scheme, levels, normals=True, **k)
    positions, du, dv = t.limit.apply(mesh["V"])
    # Interpolatory: the limit surface passes through every refined vertex.
    np.testing.assert_allclose(positions, r.V, rtol=0, atol=1e-12)
    np.testing.assert_allclose(t.limit.normals(mesh["V"]), r.normals, rtol=0, atol=1e-9)
    P, U, W = t.limit.matrices
    np.testing.assert_allclose(U @ mesh["V"], du, atol=1e-12)
    np.testing.assert_allclose(W @ mesh["V"], dv, atol=1e-12)
    assert isubd.stencils(mesh["F"], scheme, levels, **k).limit is None


def _as_cli_json(value):
    """Fractions back to the CLI's "p/q" strings, tuples to lists."""
    if isinstance(value, fractions.Fraction):
        return str(value.numerator) if value.denominator == 1 else \
            f"{value.numerator}/{value.denominator}"
    if isinstance(value, dict):
        return {k: _as_cli_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_as_cli_json(v) for v in value]
    return value


@pytest.mark.parametrize("kwargs,flags", [
    (dict(arity=2, points=4), ["--arity", 2, "--points", 4]),
    (dict(arity=3, points=4, tensions=["1/20", "1/20"]),
     ["--arity", 3, "--points", 4, "--tension", "1/20", "--tension", "1/20"]),
    (dict(scheme=isubd.Lagrange(arity=(2, 3), points=(4, 6))),
     ["--scheme", "lagrange", "--arity", "2x3", "--points", "4x6"]),
    (dict(scheme=isubd.Kobbelt(omega=1), valences=[3, 5]),
     ["--scheme", "kobbelt", "--valence", "3,5"]),
    (dict(arity=2, points=4, scan_tension=True, max_steps=4),
     ["--arity", 2, "--points", 4, "--scan-tension", "--max-steps", 4]),
])
def test_analyze_equals_the_cli_json(kwargs, flags):
    expected = json.loads(cli("analyze", *flags, "--format", "json").stdout)
    got = isubd.analyze(**kwargs)
    assert _as_cli_json(got) == expected
    if "scan_tension" not in kwargs and "scheme" not in kwargs:
        assert isinstance(got["continuity"]["norm"], fractions.Fraction)
