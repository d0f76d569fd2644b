#!/usr/bin/env python3
"""Markdown table of the location benchmarks (BM_Location* in bench/fvarLimitBench.cpp).

Usage: bench/location_report.py LABEL=bench.json [LABEL=bench.json ...]
where each bench.json is isubd_bench's --benchmark_out (format json) of one run with
--benchmark_repetitions=N, and LABEL names the run (e.g. 1t, 2t for OMP_NUM_THREADS).
Times are the median of the repetitions with their min-max; every ratio is between medians of
the same run. Aggregates are not used: they have no min or max.
"""
import json
import statistics
import sys

MESHES = ("valences1k", "grid316")  # those in the runs


def load(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type", "iteration") != "iteration":
            continue
        name = b["run_name"].removesuffix("/real_time")
        runs.setdefault(name, []).append(b)
    return runs


def ms(runs, name):
    times = [b["real_time"] for b in runs[name]]  # the benchmarks' unit is ms
    return statistics.median(times), min(times), max(times)


def fmt(t):
    median, lo, hi = t
    digits = 0 if median >= 100 else (1 if median >= 10 else 2)
    return f"{median:.{digits}f} ({lo:.{digits}f}-{hi:.{digits}f})"


def main(args):
    print("| run | mesh | side | build ms | eval ms, osd-cpu | eval ms, isubd evaluator "
          "| ns per location: build, evals | stencils | entries per stencil | table MB |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    ratios = []
    for arg in args:
        label, path = arg.split("=", 1)
        runs = load(path)
        for mesh in MESHES:
            if f"BM_LocationBuild/isubd/{mesh}" not in runs:
                continue
            medians = {}
            for side in ("isubd", "osd"):
                build = ms(runs, f"BM_LocationBuild/{side}/{mesh}")
                cpu = ms(runs, f"BM_LocationEval/{side}/{mesh}/osdcpu")
                own = ms(runs, f"BM_LocationEval/{side}/{mesh}/isubd")
                b = runs[f"BM_LocationBuild/{side}/{mesh}"][0]
                medians[side] = (build[0], cpu[0], own[0])
                ns = ", ".join(f"{t[0] * 1e6 / b['stencils']:.0f}" for t in (build, cpu, own))
                print(f"| {label} | {mesh} | {side} | {fmt(build)} | {fmt(cpu)} | {fmt(own)} "
                      f"| {ns} | {b['stencils']:,.0f} | {b['weights_per_stencil']:.1f} "
                      f"| {b['table_bytes'] / 1e6:.1f} |")
            i, o = medians["isubd"], medians["osd"]
            ratios.append((label, mesh, i[0] / o[0], i[1] / o[1], i[2] / o[1], i[2] / o[2]))
    print()
    print("| run | mesh | build isubd / osd | eval isubd / osd, osd-cpu both "
          "| eval isubd (own evaluator) / osd (osd-cpu) | eval isubd / osd, isubd evaluator both |")
    print("|---|---|---|---|---|---|")
    for label, mesh, build, cpu, mixed, own in ratios:
        print(f"| {label} | {mesh} | {build:.1f} | {cpu:.2f} | {mixed:.2f} | {own:.2f} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
