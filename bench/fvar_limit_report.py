#!/usr/bin/env python3
"""Markdown tables of the face-varying and limit benchmarks (bench/fvarLimitBench.cpp).

Usage: bench/fvar_limit_report.py bench.json
where bench.json is isubd_bench's --benchmark_out (format json), run with
--benchmark_repetitions=N: medians are taken, and every ratio is between benchmarks of the
same run. Without repetitions the single runs are used.
"""
import json
import sys

CASES = (("FVar", "valences1k", 3), ("FVar", "valences1k", 4), ("FVar", "grid316", 1),
         ("Limit", "valences1k", 3), ("Limit", "valences1k", 4), ("Limit", "grid316", 1))


def main(path):
    with open(path) as f:
        data = json.load(f)
    runs, repetitions = {}, 1
    for b in data["benchmarks"]:
        repetitions = max(repetitions, b.get("repetitions", 1))
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                runs[b["run_name"]] = b
        else:
            runs.setdefault(b["run_name"], b)

    def get(kind, what, mesh, level):
        return runs.get(f"BM_{kind}{what}/{mesh}/{level}")

    def ms(b):
        return None if b is None else b["real_time"]

    def ratio(a, b):
        return "-" if a is None or b is None else f"{a / b:.2f}"

    def fmt(t):
        return "-" if t is None else f"{t:.0f}" if t >= 100 else f"{t:.1f}" if t >= 10 \
            else f"{t:.2f}"

    print(f"Run {data['context'].get('date')}, "
          + (f"medians of {repetitions} repetitions.\n" if repetitions > 1 else "one repetition.\n"))
    print("| table | mesh | level | stencils isubd / osd | weights per stencil isubd / osd |"
          " table MB isubd / osd | build ms isubd | build ms osd | isubd / osd |")
    print("|---|---|---|---|---|---|---|---|---|")
    # "limit, locations": isubd's location factory at OpenSubdiv's points (isubdloc).
    for kind, mesh, level in CASES:
        o = get(kind, "Build/osd", mesh, level)
        for side, name in (("isubd", kind.lower()), ("isubdloc", kind.lower() + ", locations")):
            i = get(kind, "Build/" + side, mesh, level)
            if i is None or o is None:
                continue
            print(f"| {name} | {mesh} | {level}"
                  f" | {i['stencils']:,.0f} / {o['stencils']:,.0f}"
                  f" | {i['weights_per_stencil']:.1f} / {o['weights_per_stencil']:.1f}"
                  f" | {i['table_bytes'] / 1e6:.1f} / {o['table_bytes'] / 1e6:.1f}"
                  f" | {fmt(ms(i))} | {fmt(ms(o))} | {ratio(ms(i), ms(o))} |")
    print()
    print("| table | mesh | level | isubd table, osd-cpu ms | osd table, osd-cpu ms |"
          " isubd / osd (same evaluator) | isubd table, isubd ms | osd table, isubd ms |"
          " isubd-isubd / osd-osdcpu | isubd-isubd GB/s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for kind, mesh, level in CASES:
        e = {p: get(kind, "Eval/" + p, mesh, level)
             for p in ("isubd-osdcpu", "osd-osdcpu", "isubd-isubd", "osd-isubd")}
        if any(b is None for b in e.values()):
            continue
        t = {p: ms(b) for p, b in e.items()}
        print(f"| {kind.lower()} | {mesh} | {level} | {fmt(t['isubd-osdcpu'])}"
              f" | {fmt(t['osd-osdcpu'])} | {ratio(t['isubd-osdcpu'], t['osd-osdcpu'])}"
              f" | {fmt(t['isubd-isubd'])} | {fmt(t['osd-isubd'])}"
              f" | {ratio(t['isubd-isubd'], t['osd-osdcpu'])}"
              f" | {e['isubd-isubd']['bytes_per_second'] / 1e9:.1f} |")


if __name__ == "__main__":
    main(sys.argv[1])
