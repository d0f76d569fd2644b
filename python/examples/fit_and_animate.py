#!/usr/bin/env python3
"""docs/python.md's worked example: the subdivision matrix in a least-squares fit, then a
table applied to an animated cage.

  PYTHONPATH=build/release/python /usr/bin/python3 python/examples/fit_and_animate.py [MESH.obj]
"""

import pathlib
import sys

import numpy as np
import scipy.sparse.linalg

import isubd


def read_quads(path):
    V, F = [], []
    for line in pathlib.Path(path).read_text().splitlines():
        w = line.split()
        if w and w[0] == "v":
            V.append([float(x) for x in w[1:4]])
        elif w and w[0] == "f":
            F.append([int(c.split("/")[0]) - 1 for c in w[1:]])
    return np.array(V), F  # F: a list of faces (triangles here, any polygons)


def main():
    root = pathlib.Path(__file__).resolve().parents[2]
    V, F = read_quads(sys.argv[1] if len(sys.argv) > 1 else root / "assets" / "icosphere.obj")
    V = V - V.mean(axis=0)

    # 1. The refined surface is M @ V: M is the level-3 subdivision matrix.
    table = isubd.stencils(F, isubd.Kobbelt(), levels=3)
    M = table.matrix  # scipy.sparse.csr_matrix, refined x control
    refined = M @ V

    # 2. Fit: the control points whose refined surface is nearest the unit sphere, in the
    # least-squares sense over all refined vertices (targets: each refined vertex pushed
    # out to the sphere along its direction; two rounds, as the directions move).
    C = V / np.linalg.norm(V, axis=1, keepdims=True)
    for _ in range(2):
        S = M @ C
        target = S / np.linalg.norm(S, axis=1, keepdims=True)
        C = np.column_stack([scipy.sparse.linalg.lsqr(M, target[:, k], atol=1e-12,
                                                      btol=1e-12)[0] for k in range(3)])
    before = np.linalg.norm(M @ (V / np.linalg.norm(V, axis=1, keepdims=True)), axis=1)
    after = np.linalg.norm(M @ C, axis=1)
    for name, r in (("control points on the sphere", before), ("fitted control points", after)):
        print(f"{name:29s} refined radius - 1: rms {np.sqrt(np.mean((r - 1) ** 2)):.5f}, "
              f"max {np.abs(r - 1).max():.5f}")

    # 3. Animation: the topology is fixed, so the table is built once and applied to every
    # frame of the cage at once ((frames, n, 3) float32, every core, the GIL released).
    t = np.linspace(0, 1, 24, dtype=np.float32)[:, None]
    angle = 0.8 * t * C[None, :, 2].astype(np.float32)  # a twist about z, growing per frame
    cage = np.stack([np.cos(angle) * C[:, 0] - np.sin(angle) * C[:, 1],
                     np.sin(angle) * C[:, 0] + np.cos(angle) * C[:, 1],
                     np.broadcast_to(C[:, 2], angle.shape)], axis=-1).astype(np.float32)
    frames = table.apply(cage)
    print(f"{len(frames)} frames of {frames.shape[1]} refined vertices, {len(table.faces)} "
          f"quads each (refined before the fit: {len(refined)})")
    return after


if __name__ == "__main__":
    main()
