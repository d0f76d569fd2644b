#!/usr/bin/env python3
"""SVG plot of table build time against evaluation time by level, from isubd_bench's JSON.

Usage: scripts/plot_build_eval.py bench.json docs/build-vs-eval.svg
Plots BM_Build/<scheme>/<level> and BM_Eval/isubd/<scheme>/<level> (and osd-cpu) on a log
scale against the level, for lagrange-2ary-4pt. Needs only the Python standard library.
"""
import json
import math
import sys


def main(src, dst):
    with open(src) as f:
        runs = {b["name"].replace("/min_time:0.500", ""): b["real_time"]
                for b in json.load(f)["benchmarks"]}
    scheme = "lagrange-2ary-4pt"
    series = [("build (isubd factory)", "BM_Build", "#c0392b"),
              ("evaluate, osd-cpu", "BM_Eval/osd-cpu", "#7f8c8d"),
              ("evaluate, isubd 1 thread", "BM_Eval/isubd", "#2471a3"),
              ("evaluate, isubd 2 threads", "BM_Eval/isubd-2t", "#27ae60")]
    levels = [1, 2, 3, 4]
    values = [runs[f"{p}/{scheme}/{l}"] for _, p, _ in series for l in levels
              if f"{p}/{scheme}/{l}" in runs]
    lo = 10 ** math.floor(math.log10(min(values)))
    hi = 10 ** math.ceil(math.log10(max(values)))
    w, h, left, top, bottom, right = 640, 400, 70, 30, 50, 200
    px = lambda l: left + (l - 1) / 3 * (w - left - right)
    py = lambda v: top + (math.log10(hi) - math.log10(v)) / (math.log10(hi) - math.log10(lo)) * (h - top - bottom)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<text x="{left}" y="18">{scheme} on a 64 x 64 grid: build vs one evaluation (ms, log scale)</text>']
    decade = lo
    while decade <= hi:
        y = py(decade)
        out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{w - right}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 8}" y="{y + 4:.1f}" text-anchor="end">{decade:g}</text>')
        decade *= 10
    for l in levels:
        out.append(f'<text x="{px(l):.1f}" y="{h - bottom + 20}" text-anchor="middle">level {l}</text>')
    for i, (label, prefix, color) in enumerate(series):
        points = [(px(l), py(runs[f"{prefix}/{scheme}/{l}"])) for l in levels
                  if f"{prefix}/{scheme}/{l}" in runs]
        path = " ".join(f"{x:.1f},{y:.1f}" for x, y in points)
        out.append(f'<polyline points="{path}" fill="none" stroke="{color}" stroke-width="2"/>')
        for x, y in points:
            out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3" fill="{color}"/>')
        ly = top + 20 + 20 * i
        out.append(f'<line x1="{w - right + 15}" y1="{ly}" x2="{w - right + 35}" y2="{ly}" stroke="{color}" stroke-width="2"/>')
        out.append(f'<text x="{w - right + 40}" y="{ly + 4}">{label}</text>')
    out.append("</svg>")
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
