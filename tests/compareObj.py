#!/usr/bin/env python3
"""Compares two OBJ files face corner by face corner: the same number of faces, of the same
sizes, and at every corner the position (v) and, when either file has them, the texture
coordinate (vt) and the normal (vn), equal within their tolerances (absolute, per
coordinate). Each file's corners are read through its own indices, so the two may number
their v, vt and vn differently (e.g. a renderer's table rows and `isubd refine`'s emitted
vertices). Where both give their faces the same v indices, every v line is compared too,
those that no face uses included.

Usage: compareObj.py A.obj B.obj TOLERANCE [UV_TOLERANCE NORMAL_TOLERANCE] (both default to
TOLERANCE). Prints the first difference, or the largest differences found."""
import sys

KINDS = ("v", "vt", "vn")  # a corner's index slots, in OBJ order
SIZES = {"v": 3, "vt": 2, "vn": 3}


def read(path):
    data = {kind: [] for kind in KINDS}
    faces = []  # per face, per corner: (v, vt, vn) indices, 0-based, None where absent
    with open(path) as f:
        for line in f:
            words = line.split()
            if not words:
                continue
            if words[0] in data:
                data[words[0]].append([float(x) for x in words[1:1 + SIZES[words[0]]]])
            elif words[0] == "f":
                face = []
                for word in words[1:]:
                    parts = word.split("/") + ["", ""]
                    face.append(tuple(int(p) - 1 if p else None for p in parts[:3]))
                faces.append(face)
    return data, faces


def largest_difference(p, q):
    return max(abs(x - y) for x, y in zip(p, q))


def main():
    a, b = sys.argv[1], sys.argv[2]
    tolerance = float(sys.argv[3])
    tolerances = {"v": tolerance, "vt": tolerance, "vn": tolerance}
    if len(sys.argv) > 5:
        tolerances["vt"], tolerances["vn"] = float(sys.argv[4]), float(sys.argv[5])
    da, fa = read(a)
    db, fb = read(b)
    if [len(f) for f in fa] != [len(f) for f in fb]:
        first = next(i for i in range(min(len(fa), len(fb)) + 1)
                     if i >= len(fa) or i >= len(fb) or len(fa[i]) != len(fb[i]))
        print(f"faces differ in size or count from face {first} ({len(fa)} and {len(fb)} faces)")
        return 1
    kinds = [kind for slot, kind in enumerate(KINDS)
             if any(c[slot] is not None for f in fa + fb for c in f)]
    worst = {kind: 0.0 for kind in kinds}
    for i, (face_a, face_b) in enumerate(zip(fa, fb)):
        for corner, (ca, cb) in enumerate(zip(face_a, face_b)):
            for kind in kinds:
                slot = KINDS.index(kind)
                if ca[slot] is None or cb[slot] is None:
                    print(f"face {i} corner {corner}: {kind} in one file only")
                    return 1
                p, q = da[kind][ca[slot]], db[kind][cb[slot]]
                d = largest_difference(p, q)
                worst[kind] = max(worst[kind], d)
                if d > tolerances[kind]:
                    print(f"face {i} corner {corner}: {kind} {p} and {q} differ by {d} > "
                          f"{tolerances[kind]}")
                    return 1
    alike = [[c[0] for c in f] for f in fa] == [[c[0] for c in f] for f in fb]
    if alike:
        if len(da["v"]) != len(db["v"]):
            print(f"{a} has {len(da['v'])} vertices, {b} has {len(db['v'])}")
            return 1
        for i, (p, q) in enumerate(zip(da["v"], db["v"])):
            d = largest_difference(p, q)
            worst["v"] = max(worst["v"], d)
            if d > tolerances["v"]:
                print(f"vertex {i}: {p} and {q} differ by {d} > {tolerances['v']}")
                return 1
    largest = ", ".join(f"{kind} {worst[kind]:.3g}" for kind in kinds)
    lines = f"; all {len(da['v'])} v lines by index" if alike else ""
    print(f"{len(fa)} faces agree at every corner{lines} (largest differences: {largest})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
