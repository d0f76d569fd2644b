#!/usr/bin/env python3
"""Writes the meshes in assets/ that are generated rather than drawn (see assets/README.md).

Usage: scripts/make_assets.py   (from the repository root; overwrites the files it names)
"""
import math


def write_obj(path, comment, points, faces, tags=()):
    with open(path, "w") as f:
        for line in comment.strip().splitlines():
            f.write("# " + line + "\n")
        for p in points:
            f.write("v %.6f %.6f %.6f\n" % tuple(p))
        for face in faces:
            f.write("f " + " ".join(str(i + 1) for i in face) + "\n")
        for t in tags:
            f.write("t " + t + "\n")


def linear_split(points, faces):
    """Every k-gon into k quads through its centroid and edge midpoints (Far's order)."""
    out = [list(p) for p in points]
    centroid = []
    for face in faces:
        c = [sum(points[v][i] for v in face) / len(face) for i in range(3)]
        centroid.append(len(out))
        out.append(c)
    mids = {}
    for face in faces:
        for k in range(len(face)):
            a, b = face[k], face[(k + 1) % len(face)]
            key = (min(a, b), max(a, b))
            if key not in mids:
                mids[key] = len(out)
                out.append([(points[a][i] + points[b][i]) / 2 for i in range(3)])
    quads = []
    for f, face in enumerate(faces):
        n = len(face)
        for k in range(n):
            a, b, z = face[k], face[(k + 1) % n], face[k - 1]
            quads.append([a, mids[(min(a, b), max(a, b))], centroid[f], mids[(min(z, a), max(z, a))]])
    return out, quads


def decagon_prism():
    """A closed prism over a decagon: the top split into an octagon and a quad, the bottom
    into a pentagon, a hexagon and a triangle; sides are quads."""
    n = 10
    top = [[math.cos(2 * math.pi * i / n), math.sin(2 * math.pi * i / n), 0.6] for i in range(n)]
    bottom = [[p[0], p[1], -0.6] for p in top]
    points = bottom + top
    b = list(range(n))
    t = [n + i for i in range(n)]
    faces = []
    # Bottom faces seen from below (clockwise from above).
    faces.append([b[4], b[3], b[2], b[1], b[0]])               # pentagon
    faces.append([b[9], b[8], b[7], b[6], b[5], b[4]])         # hexagon
    faces.append([b[0], b[9], b[4]])                           # triangle
    faces.append([t[i] for i in range(8)])                     # octagon
    faces.append([t[7], t[8], t[9], t[0]])                     # quad
    for i in range(n):
        j = (i + 1) % n
        faces.append([b[i], b[j], t[j], t[i]])
    return points, faces


def star_patch(valence, rings, z=lambda x, y: 0.0):
    """An open patch of `rings` quad rings around one vertex of the given valence."""
    points = [[0.0, 0.0, z(0, 0)]]
    index = {}

    def vid(s, a, b):
        if a == 0 and b == 0:
            return 0
        if b == 0:
            key = (s % valence, a, 0)
        elif a == 0:
            key = ((s + 1) % valence, b, 0)
        else:
            key = (s % valence, a, b)
        if key not in index:
            s0, a0, b0 = key
            t0, t1 = 2 * math.pi * s0 / valence, 2 * math.pi * (s0 + 1) / valence
            x = a0 * math.cos(t0) + b0 * math.cos(t1)
            y = a0 * math.sin(t0) + b0 * math.sin(t1)
            index[key] = len(points)
            points.append([x, y, z(x, y)])
        return index[key]

    faces = []
    for s in range(valence):
        for a in range(rings):
            for b_ in range(rings):
                faces.append([vid(s, a, b_), vid(s, a + 1, b_), vid(s, a + 1, b_ + 1),
                              vid(s, a, b_ + 1)])
    return points, faces


def fan_patch(sectors, rings, angle):
    """An open patch of `sectors` quad sectors around a boundary vertex, spanning `angle`:
    3 sectors give a boundary vertex of valence 4 (an irregular boundary vertex)."""
    points, index = [[0.0, 0.0, 0.0]], {}

    def vid(s, a, b):
        if a == 0 and b == 0:
            return 0
        key = (s + 1, b, 0) if a == 0 else (s, a, b)
        if key not in index:
            s0, a0, b0 = key
            t0, t1 = angle * s0 / sectors, angle * (s0 + 1) / sectors
            x = a0 * math.cos(t0) + b0 * math.cos(t1)
            y = a0 * math.sin(t0) + b0 * math.sin(t1)
            index[key] = len(points)
            points.append([x, y, 0.15 * math.sin(x) * math.cos(y)])
        return index[key]

    faces = []
    for s in range(sectors):
        for a in range(rings):
            for b_ in range(rings):
                faces.append([vid(s, a, b_), vid(s, a + 1, b_), vid(s, a + 1, b_ + 1),
                              vid(s, a, b_ + 1)])
    return points, faces


def grid(nu, nv, z):
    """An open nu x nv quad grid, vertex (i, j) at (i, j, z(i, j)), index j * (nu + 1) + i."""
    points = [[i, j, z(i, j)] for j in range(nv + 1) for i in range(nu + 1)]
    faces = [[j * (nu + 1) + i, j * (nu + 1) + i + 1, (j + 1) * (nu + 1) + i + 1,
              (j + 1) * (nu + 1) + i] for j in range(nv) for i in range(nu)]
    return points, faces


def column(nu, i, j0, j1):
    """The 0-based vertex pairs of the grid edges along x = i from y = j0 to y = j1."""
    pairs = []
    for j in range(j0, j1):
        pairs += [j * (nu + 1) + i, (j + 1) * (nu + 1) + i]
    return pairs


def icosphere():
    """The icosahedron with each triangle split into four, projected to the unit sphere:
    42 vertices (12 of valence 5, 30 of valence 6), 80 triangles."""
    t = (1 + 5 ** 0.5) / 2
    points = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
              (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    ico = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
           (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
           (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    mid = {}

    def m(a, b):
        key = (min(a, b), max(a, b))
        if key not in mid:
            mid[key] = len(points)
            points.append(tuple((points[a][k] + points[b][k]) / 2 for k in range(3)))
        return mid[key]
    faces = []
    for a, b, c in ico:
        ab, bc, ca = m(a, b), m(b, c), m(c, a)
        faces += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    unit = [tuple(x / math.sqrt(sum(y * y for y in p)) for x in p) for p in points]
    return unit, faces


def main():
    prism_points, prism_faces = decagon_prism()
    write_obj("assets/icosphere.obj", """
An 80-triangle icosphere on the unit sphere (scripts/make_assets.py): the triangle mesh of
the split level's tests and goldens (docs/schemes.md, "Triangles and n-gons").
""", *icosphere())
    write_obj("assets/prism-mixed.obj", """
isubd asset: a closed decagonal prism whose caps are split into an octagon, a quad, a
pentagon, a hexagon and a triangle (faces of 3, 4, 5, 6 and 8 vertices).
Written by scripts/make_assets.py.""", prism_points, prism_faces)

    points, quads = linear_split(prism_points, prism_faces)
    write_obj("assets/closed-valences.obj", """
isubd asset: a closed all-quad mesh with vertices of valence 3, 4, 5, 6 and 8: the linear
split of prism-mixed.obj. Written by scripts/make_assets.py.""", points, quads)

    p2, q2 = linear_split(*linear_split(points, quads))
    write_obj("assets/closed-valences-1k.obj", """
isubd asset: closed-valences.obj split linearly twice more (1,056 quads; the same irregular
vertices, now far apart). Benchmarks. Written by scripts/make_assets.py.""", p2, q2)

    points, faces = star_patch(5, 3, lambda x, y: 0.1 * (x * x - y * y))
    write_obj("assets/open-star5.obj", """
isubd asset: an open patch of 3 quad rings around an interior vertex of valence 5.
Written by scripts/make_assets.py.""", points, faces)

    points, faces = fan_patch(3, 3, math.pi)
    write_obj("assets/open-fan3.obj", """
isubd asset: an open half-disc patch of 3 quad sectors (3 rings each) around a boundary
vertex of valence 4 (irregular boundary vertex). Written by scripts/make_assets.py.""",
              points, faces)

    cube = [[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)]
    write_obj("assets/cube.obj", """
isubd asset: the unit cube, 6 quads, every vertex of valence 3. Written by
scripts/make_assets.py.""", cube, [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3],
                                   [0, 4, 6, 2], [1, 3, 7, 5]])

    nu, nv = 16, 8
    torus = []
    for j in range(nv):
        for i in range(nu):
            u, v = 2 * math.pi * i / nu, 2 * math.pi * j / nv
            r = 1 + 0.4 * math.cos(v)
            torus.append([r * math.cos(u), r * math.sin(u), 0.4 * math.sin(v)])
    write_obj("assets/torus.obj", """
isubd asset: a torus of 16 x 8 quads, every vertex of valence 4 (a closed regular grid).
Written by scripts/make_assets.py.""", torus,
              [[j * nu + i, j * nu + (i + 1) % nu, ((j + 1) % nv) * nu + (i + 1) % nu,
                ((j + 1) % nv) * nu + i] for j in range(nv) for i in range(nu)])

    # A 6 x 4 grid with a crease along x = 3 and a tagged corner (0-based indices).
    nu, nv = 6, 4
    points = [[i, j, 0.25 * math.cos(i) * math.sin(j + 0.5)] for j in range(nv + 1)
              for i in range(nu + 1)]
    faces = [[j * (nu + 1) + i, j * (nu + 1) + i + 1, (j + 1) * (nu + 1) + i + 1,
              (j + 1) * (nu + 1) + i] for j in range(nv) for i in range(nu)]
    crease = []
    for j in range(nv):
        crease += [j * (nu + 1) + 3, (j + 1) * (nu + 1) + 3]
    tags = ["crease %d/1/0 %s 10" % (len(crease), " ".join(map(str, crease))),
            "corner 1/1/0 %d 10" % (2 * (nu + 1) + 3)]
    write_obj("assets/creased-grid.obj", """
isubd asset: an open 6 x 4 quad grid with a crease along the line x = 3 (OpenSubdiv's
t crease tag, 0-based vertex pairs) and a t corner at its middle vertex (3, 2).
Written by scripts/make_assets.py.""", points, faces, tags)

    # The same turned to y up, (x, y, z) -> (x, z, -y), as most OBJ files have it: the
    # viewer's default --up y shows it as --up z shows creased-grid.obj (a golden case).
    write_obj("assets/creased-grid-yup.obj", """
isubd asset: creased-grid.obj turned from z up to y up, (x, y, z) -> (x, z, -y); the same
faces and tags. Written by scripts/make_assets.py.""",
              [[x, z, 0.0 - y] for x, y, z in points], faces, tags)

    # Semi-sharp creases: one vertical curve per sharpness, 3 columns apart so that their
    # rules never meet at level 0, each ending in two darts; the last varies along its
    # length (Chaikin differs there); a fractional corner on the 2.5 curve.
    nu, nv = 16, 10
    points, faces = grid(nu, nv, lambda i, j: 0.3 * math.sin(0.7 * i) * math.cos(0.5 * j))
    tags = []
    for i, s in ((2, "1"), (5, "2"), (8, "2.5"), (11, "10")):
        pairs = column(nu, i, 2, 8)
        tags.append("crease %d/1/0 %s %s" % (len(pairs), " ".join(map(str, pairs)), s))
    pairs = column(nu, 14, 2, 8)
    tags.append("crease %d/%d/0 %s 0.5 1 1.5 2 3 4" % (len(pairs), len(pairs) // 2,
                                                        " ".join(map(str, pairs))))
    tags.append("corner 1/1/0 %d 0.5" % (5 * (nu + 1) + 8))
    write_obj("assets/semisharp-creases.obj", """
isubd asset: an open 16 x 10 quad grid (187 vertices, 160 quads) with semi-sharp creases
along x = 2, 5, 8, 11 from y = 2 to 8, of sharpness 1, 2, 2.5 and 10 (OpenSubdiv's t crease
tag, 0-based vertex pairs), one along x = 14 whose six edges have sharpness 0.5, 1, 1.5, 2,
3 and 4, and a t corner of sharpness 0.5 at (8, 5). Written by scripts/make_assets.py.""",
              points, faces, tags)

    # A hole: the middle face of a 3 x 3 grid (0-based face index, as OpenSubdiv's shapes).
    points, faces = grid(3, 3, lambda i, j: 0.2 * (i - 1.5) * (j - 1.5))
    write_obj("assets/hole.obj", """
isubd asset: an open 3 x 3 quad grid whose middle face (face 4, 0-based) is a hole (t hole
tag): it takes part in its neighbours' rules but is not emitted.
Written by scripts/make_assets.py.""", points, faces, ["hole 1/0/0 4"])

    # Five unit cubes in a row with every edge creased at sharpness 0, 1, 1.5, 2 and 10:
    # sharp for that many levels, then smooth (the docs' picture of semi-sharp creases).
    points, faces, tags = [], [], []
    for c, s in enumerate(("0", "1", "1.5", "2", "10")):
        base = len(points)
        for i in range(8):
            points.append([1.6 * c + (i & 1), (i >> 1) & 1, (i >> 2) & 1])
        cube = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
        faces += [[base + v for v in f] for f in cube]
        edges = sorted({(min(f[k], f[(k + 1) % 4]), max(f[k], f[(k + 1) % 4]))
                        for f in cube for k in range(4)})
        tags.append("crease %d/1/0 %s %s" % (2 * len(edges), " ".join(
            "%d %d" % (base + a, base + b) for a, b in edges), s))
    write_obj("assets/semisharp-cubes.obj", """
isubd asset: five unit cubes in a row, every edge of each creased (t crease) at sharpness
0, 1, 1.5, 2 and 10. Written by scripts/make_assets.py.""", points, faces, tags)

    non_manifold_assets()


def grid_at(x0, y0, nu, nv, height, points, flip=False):
    """Quads of an nu x nv unit grid at (x0, y0), z = height(x, y), appended to points."""
    base = len(points)
    for j in range(nv + 1):
        for i in range(nu + 1):
            points.append([x0 + i, y0 + j, height(x0 + i, y0 + j)])
    faces = []
    for j in range(nv):
        for i in range(nu):
            a = base + j * (nu + 1) + i
            quad = [a, a + 1, a + nu + 2, a + nu + 1]
            faces.append(quad[::-1] if flip else quad)
    return faces


def weld(points, faces):
    """Merges coincident points (the shared vertex or seam of a non-manifold asset)."""
    index, out, remap = {}, [], []
    for p in points:
        key = tuple(round(c, 9) for c in p)
        if key not in index:
            index[key] = len(out)
            out.append(p)
        remap.append(index[key])
    return out, [[remap[v] for v in f] for f in faces]


def non_manifold_assets():
    """Meshes for kobbelt.md section 7: each is non-manifold in one way."""
    def bump(x, y):
        return 0.15 * math.sin(1.3 * x + 0.4) * math.cos(0.9 * y - 0.2)

    # Two cubes sharing one corner: a closed mesh whose vertex (1, 1, 1) has two closed fans.
    points, faces = [], []
    for offset in (0.0, 1.0):
        base = len(points)
        for i in range(8):
            points.append([offset + (i & 1), offset + ((i >> 1) & 1), offset + ((i >> 2) & 1)])
        faces += [[base + v for v in f] for f in
                  [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]]
    points, faces = weld(points, faces)
    write_obj("assets/pinched-cubes.obj", """
isubd asset: two unit cubes that share the corner (1, 1, 1): a closed mesh with a pinched
vertex (two closed fans). Written by scripts/make_assets.py.""", points, faces)

    # Two open 3 x 3 grids touching at one corner: a bowtie, the vertex (0, 0) with two open fans.
    points = []
    faces = grid_at(0, 0, 3, 3, bump, points) + grid_at(-3, -3, 3, 3, bump, points)
    points, faces = weld(points, faces)
    write_obj("assets/bowtie.obj", """
isubd asset: two open 3 x 3 grids with a gentle height that touch at the vertex (0, 0): an
open bowtie (two open fans). Written by scripts/make_assets.py.""", points, faces)

    # A 4 x 3 grid and a 2 x 3 fin standing on its line x = 2: three faces on each of its
    # three edges there.
    points = []
    faces = grid_at(0, 0, 4, 3, bump, points)
    base = len(points)
    for j in range(4):
        for k in range(3):
            points.append([2.0 + 0.1 * k * k, float(j), bump(2, j) + k])
    for j in range(3):
        for k in range(2):
            a = base + j * 3 + k
            faces.append([a, a + 3, a + 4, a + 1])
    points, faces = weld(points, faces)
    write_obj("assets/fin.obj", """
isubd asset: a 4 x 3 quad grid with a gentle height and a curved 3 x 2 fin standing on its
line x = 2: three faces on each of the three edges there (non-manifold edges).
Written by scripts/make_assets.py.""", points, faces)

    # A 4 x 3 grid whose right half is oriented the other way: the faces on either side of
    # the line x = 2 traverse its edges in the same direction.
    points = []
    faces = grid_at(0, 0, 2, 3, bump, points) + grid_at(2, 0, 2, 3, bump, points, flip=True)
    points, faces = weld(points, faces)
    write_obj("assets/flipped-half.obj", """
isubd asset: a 4 x 3 quad grid with a gentle height whose right half (x >= 2) is oriented
the other way: inconsistently oriented face pairs along x = 2. Written by
scripts/make_assets.py.""", points, faces)


if __name__ == "__main__":
    main()
