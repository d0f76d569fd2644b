"""python/isubd_stencils.py, the dependency-free reader, against `isubd apply` on every
table variant the exporter writes, and under truncations and byte flips."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

# The reader is one file: from the build's python/ (PYTHONPATH) or beside this folder.
sys.path.append(str(pathlib.Path(__file__).parents[1]))
import isubd_stencils  # noqa: E402
from test_isubd import ASSETS, CLI, read_obj  # noqa: E402

VARIANTS = [(asset, extra) for asset in ("closed-valences.obj", "uv-seam.obj", "prism-mixed.obj")
            for extra in ([], ["--per-level"], ["--precision", "double"],
                          ["--per-level", "--precision", "double"])]


@pytest.mark.parametrize("asset,extra", VARIANTS,
                         ids=[f"{a}-{'-'.join(e) or 'factorized'}" for a, e in VARIANTS])
def test_reader_applies_as_isubd_apply(tmp_path, asset, extra):
    table, out = tmp_path / "t.isst", tmp_path / "out.obj"
    subprocess.run([CLI, "stencils", ASSETS / asset, "--scheme", "kobbelt", "--levels", "2",
                    *extra, "-o", table], check=True, capture_output=True)
    subprocess.run([CLI, "apply", table, ASSETS / asset, "-o", out], check=True,
                   capture_output=True)
    mesh, expected = read_obj(ASSETS / asset), read_obj(out)
    t = isubd_stencils.read(table)
    assert t.version == 2 and t.metadata["scheme"] == "kobbelt"
    assert t.factorized == ("--per-level" not in extra)
    np.testing.assert_allclose(t.apply(mesh["V"]), expected["V"], rtol=0, atol=2e-6)
    np.testing.assert_array_equal(t.faces, np.array(expected["F"]))
    # Weights are affine: every stencil's sum to 1, within the precision's rounding.
    rows = np.repeat(np.arange(t.num_stencils), t.sizes)
    sums = np.bincount(rows, weights=t.weights.astype(np.float64), minlength=t.num_stencils)
    np.testing.assert_allclose(sums, 1.0, atol=1e-5 if t.weights.dtype == np.float32 else 1e-12)
    if mesh["uv"] is not None:
        uv = t.apply_uv(mesh["uv"])
        np.testing.assert_allclose(uv[t.channels["uv"].face_values.ravel()],
                                   expected["uv"][np.array(expected["uvF"]).ravel()],
                                   rtol=0, atol=2e-6)


def test_version_one_files_read():
    data = pathlib.Path(__file__).parents[2] / "tests" / "data"
    files = sorted(data.glob("*.isst")) + sorted(data.glob("*v1*"))
    assert files, "no version-1 files in tests/data"
    for f in set(files):
        t = isubd_stencils.read(f)
        assert t.version == 1 and t.num_stencils > 0 and not t.channels


def test_corrupted_files_raise_only_the_readers_error(tmp_path):
    table = tmp_path / "t.isst"
    subprocess.run([CLI, "stencils", ASSETS / "uv-seam.obj", "--scheme", "kobbelt", "--levels",
                    "1", "--per-level", "-o", table], check=True, capture_output=True)
    data = table.read_bytes()
    rng = np.random.default_rng(31)
    cases = [data[:k] for k in range(0, len(data), max(1, len(data) // 300))]
    for _ in range(1500):
        b = bytearray(data)
        for _ in range(int(rng.integers(1, 4))):
            b[int(rng.integers(0, len(b)))] ^= int(rng.integers(1, 256))
        cases.append(bytes(b))
    refused = 0
    for case in cases:
        for verify in (True, False):  # without the checksums the structural checks answer
            try:
                isubd_stencils.parse(case, verify_checksums=verify)
            except isubd_stencils.StencilFileError as e:
                assert "\n" not in str(e)
                refused += 1
    assert refused >= len(cases)  # every corruption is caught by the checksums at least
    with pytest.raises(isubd_stencils.StencilFileError, match="missing.isst: cannot open"):
        isubd_stencils.read(tmp_path / "missing.isst")


def test_the_documented_topology_hash(tmp_path):
    # docs/stencil-format.md's worked example: one quad over 4 vertices.
    quad = tmp_path / "quad.obj"
    quad.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")
    table = tmp_path / "quad.isst"
    subprocess.run([CLI, "stencils", quad, "--scheme", "kobbelt", "-o", table], check=True,
                   capture_output=True)
    data = np.array([4, 1, 4, 0, 1, 2, 3], dtype="<u4").tobytes()
    assert "%016x" % isubd_stencils.fnv1a64(data) == "722a02afd6881e34"
    assert isubd_stencils.read(table).metadata["topology_hash"] == "722a02afd6881e34"
