#!/usr/bin/env python3
"""Compares two OBJ files: the same faces, and vertex positions equal within TOLERANCE
(absolute). Usage: compareObj.py A.obj B.obj TOLERANCE. Prints the first difference."""
import sys


def read(path):
    vertices, faces = [], []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            words = line.split()
            if not words:
                continue
            if words[0] == "v":
                vertices.append((number, [float(x) for x in words[1:4]]))
            elif words[0] == "f":
                faces.append([int(w.split("/")[0]) for w in words[1:]])
    return vertices, faces


def main():
    a, b, tolerance = sys.argv[1], sys.argv[2], float(sys.argv[3])
    va, fa = read(a)
    vb, fb = read(b)
    if len(va) != len(vb):
        print(f"{a} has {len(va)} vertices, {b} has {len(vb)}")
        return 1
    if fa != fb:
        first = next(i for i in range(min(len(fa), len(fb)) + 1)
                     if i >= len(fa) or i >= len(fb) or fa[i] != fb[i])
        print(f"faces differ from face {first} ({len(fa)} and {len(fb)} faces)")
        return 1
    worst = 0.0
    for i, ((_, p), (_, q)) in enumerate(zip(va, vb)):
        d = max(abs(x - y) for x, y in zip(p, q))
        worst = max(worst, d)
        if d > tolerance:
            print(f"vertex {i}: {p} and {q} differ by {d} > {tolerance}")
            return 1
    print(f"{len(va)} vertices and {len(fa)} faces agree (largest difference {worst:.3g})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
