#!/usr/bin/env python3
"""Fails if any file of isubd includes a layer above its own, or if CMakeLists.txt links a
layer to one above it. The stack, lowest first (docs/architecture.md):

    mask < topology < stencils < far < {osd, io} < analysis < tools < {cli, viewer, python}

osd and io sit side by side and include neither each other; nor do the front ends (cli,
viewer and the Python bindings in python/src).
Usage: layersTest.py SOURCE_DIR
"""
import pathlib
import re
import sys

RANK = {"mask": 0, "topology": 1, "stencils": 2, "far": 3, "osd": 4, "io": 4,
        "analysis": 5, "tools": 6, "cli": 7, "viewer": 7, "python": 7}
INCLUDE = re.compile(r'^\s*#\s*include\s+"isubd/([a-z]+)/')


def layer_of(root, path):
    rel = path.relative_to(root).parts
    if rel[0] == "stencils":
        return "stencils"
    if rel[0] == "viewer":
        return "viewer"
    if rel[0] == "python":
        return "python"
    if rel[:2] == ("src", "cli"):
        return "cli"
    if rel[:2] == ("src", "isubd"):
        return rel[2]
    return None


def allowed(own, other):
    return other == own or RANK[other] < RANK[own]


def main():
    root = pathlib.Path(sys.argv[1]).resolve()
    problems = []
    files = [p for d in ("src", "stencils", "viewer", "python") for p in (root / d).rglob("*")
             if p.suffix in (".h", ".cpp")]
    for path in sorted(files):
        own = layer_of(root, path)
        if own not in RANK:
            problems.append(f"{path.relative_to(root)}: in no layer")
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            other = m.group(1)
            if other not in RANK:
                problems.append(f"{path.relative_to(root)}:{number}: includes unknown layer '{other}'")
            elif not allowed(own, other):
                problems.append(f"{path.relative_to(root)}:{number}: {own} includes {other}, "
                                f"a layer above or beside it")
    # The build: each layer target links only to layers below it.
    cmake = (root / "CMakeLists.txt").read_text()
    for m in re.finditer(r"isubd_add_layer\((\w+)([^)]*)\)", cmake):
        own = m.group(1)
        for other in re.findall(r"isubd_(\w+)", m.group(2)):
            if other in RANK and not (other != own and RANK[other] < RANK[own]):
                problems.append(f"CMakeLists.txt: layer {own} links isubd_{other}")
    layers = re.findall(r"isubd_add_layer\((\w+)", cmake)
    if sorted(layers) != sorted(k for k in RANK if k not in ("cli", "viewer", "python")):
        problems.append(f"CMakeLists.txt: the layer targets are {layers}")
    for p in problems:
        print(p)
    print(f"layers: {len(files)} files checked, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
