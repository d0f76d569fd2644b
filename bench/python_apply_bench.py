#!/usr/bin/env python3
"""StencilTable.apply against scipy's sparse product on the same table, in one run
(docs/performance.md, "Python: StencilTable.apply").

  * a 1M-vertex table (a 250 x 250 torus of quads, Kobbelt, level 2: 1,000,000 refined
    vertices over 62,500 control points), ten frames of (n, 3) float32 at once:
    table.apply(frames) against scipy's best form of the same product, the float32 matrix
    times the frames side by side as one (n, 30) block;
  * the per-call overhead: apply on a 100-control-point table (a 10 x 10 torus, level 1).

Reports the fastest of --repeat runs of each and the ratios. --smoke: small sizes, one run
(ctest's check that the program works; it asserts nothing about time).

  PYTHONPATH=build/release/python OMP_NUM_THREADS=2 /usr/bin/python3 bench/python_apply_bench.py
"""

import argparse
import time

import numpy as np

import isubd


def torus_faces(nu, nv):
    i, j = np.meshgrid(np.arange(nu), np.arange(nv))
    i, j = i.ravel(), j.ravel()
    i1, j1 = (i + 1) % nu, (j + 1) % nv
    return np.stack([j * nu + i, j * nu + i1, j1 * nu + i1, j1 * nu + i], axis=1)


def torus_points(nu, nv):
    u, v = np.meshgrid(2 * np.pi * np.arange(nu) / nu, 2 * np.pi * np.arange(nv) / nv)
    u, v = u.ravel(), v.ravel()
    r = 1 + 0.4 * np.cos(v)
    return np.stack([r * np.cos(u), r * np.sin(u), 0.4 * np.sin(v)], axis=1)


def fastest(function, repeat, number=1):
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            function()
        best = min(best, (time.perf_counter() - start) / number)
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--smoke", action="store_true")
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    n, frames, repeat = (250, 10, args.repeat) if not args.smoke else (20, 3, 1)

    F = torus_faces(n, n)
    table = isubd.stencils(F, isubd.Kobbelt(), 2)
    rng = np.random.default_rng(1)
    P = (torus_points(n, n)[None] + 0.01 * rng.standard_normal((frames, n * n, 3)))
    P = P.astype(np.float32)
    M = table.matrix.astype(np.float32)
    block = np.ascontiguousarray(P.transpose(1, 0, 2).reshape(n * n, 3 * frames))

    ours = fastest(lambda: table.apply(P), repeat)
    scipy_time = fastest(lambda: M @ block, repeat)
    # The same values, whichever way they are computed.
    got = table.apply(P)
    ref = (M @ block).reshape(-1, frames, 3).transpose(1, 0, 2)
    assert np.abs(got - ref).max() < 1e-4

    small = isubd.stencils(torus_faces(10, 10), isubd.Kobbelt(), 1)
    q = torus_points(10, 10).astype(np.float32)
    calls = 2000 if not args.smoke else 10
    overhead = fastest(lambda: small.apply(q), repeat, calls)
    small_scipy = small.matrix.astype(np.float32)
    overhead_scipy = fastest(lambda: small_scipy @ q, repeat, calls)

    print(f"table: {table.num_stencils} stencils over {table.num_control} control points, "
          f"{table.matrix.nnz} weights; {frames} frames float32")
    print(f"StencilTable.apply(frames)        {ours * 1e3:9.2f} ms")
    print(f"scipy float32 matrix @ (n, {3 * frames}) block {scipy_time * 1e3:9.2f} ms")
    print(f"ratio scipy / apply               {scipy_time / ours:9.2f} x")
    print(f"apply on a {small.num_control}-point table       {overhead * 1e6:9.2f} us per call "
          f"(scipy @: {overhead_scipy * 1e6:.2f} us)")


if __name__ == "__main__":
    main()
