#!/usr/bin/env python3
"""Markdown tables from isubd_bench's JSON output (--benchmark_out=FILE --benchmark_out_format=json).

Usage: scripts/bench_report.py bench.json
Every ratio is taken between benchmarks of the same run.
"""
import json
import sys


def main(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        name = b["name"].replace("/min_time:0.500", "")
        runs[name] = b

    def ms(name):
        b = runs.get(name)
        return None if b is None else b["real_time"] if b["time_unit"] == "ms" else None

    ctx = data["context"]
    print(f"Machine: {ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz; "
          f"run {ctx.get('date')}.\n")
    triad = {t: runs.get(f"BM_Triad/{t}t") for t in (1, 2)}
    if triad[1]:
        print("Triad bandwidth: " + ", ".join(
            f"{t} thread(s) {triad[t]['bytes_per_second'] / 1e9:.1f} GB/s" for t in (1, 2)
            if triad[t]) + ".\n")
    print("| scheme | level | stencils | weights | table MB | build ms | build / catmark |"
          " build ns/weight | osd-cpu ms | osd-omp ms | osd-cpu / catmark | isubd ms |"
          " osd-cpu / isubd | isubd GB/s (% triad) | isubd-2t ms | 1t / 2t |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for scheme, levels in (("lagrange-2ary-4pt", (1, 2, 3, 4)), ("lagrange-3ary-4pt", (2, 3)),
                           ("catmark", (3, 4)), ("kobbelt", (3, 4)),
                           ("catmark-irregular", (3, 4))):
        for level in levels:
            build = runs.get(f"BM_Build/{scheme}/{level}")
            if build is None:
                continue
            reference = "catmark-irregular" if scheme in ("kobbelt", "catmark-irregular") else "catmark"
            cat_build = ms(f"BM_Build/{reference}/{level}")
            cpu = ms(f"BM_Eval/osd-cpu/{scheme}/{level}")
            omp = ms(f"BM_Eval/osd-omp/{scheme}/{level}")
            cat_cpu = ms(f"BM_Eval/osd-cpu/{reference}/{level}")
            # Ratios only between tables of the same refined mesh (same stencil count).
            cat = runs.get(f"BM_Build/{reference}/{level}")
            same = cat is not None and cat["stencils"] == build["stencils"]
            ratio = lambda a, b: f"{a / b:.2f}" if same and a and b else "-"
            own = ms(f"BM_Eval/isubd/{scheme}/{level}")
            own2 = ms(f"BM_Eval/isubd-2t/{scheme}/{level}")
            gbs = runs[f"BM_Eval/isubd/{scheme}/{level}"]["bytes_per_second"] / 1e9
            share = f" ({100 * gbs * 1e9 / triad[1]['bytes_per_second']:.0f} %)" if triad[1] else ""
            print(f"| {scheme} | {level} | {build['stencils']:,.0f} | {build['weights']:,.0f} | "
                  f"{build['table_bytes'] / 1e6:.1f} | {build['real_time']:.0f} | "
                  f"{ratio(build['real_time'], cat_build)} | "
                  f"{build['real_time'] * 1e6 / build['weights']:.0f} | {cpu:.1f} | {omp:.1f} | "
                  f"{ratio(cpu, cat_cpu)} | {own:.2f} | {cpu / own:.1f} | {gbs:.1f}{share} | "
                  f"{own2:.2f} | {own / own2:.2f} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "bench.json")
