#!/usr/bin/env bash
# Two builds of isubd measured side by side in one run, interleaved (docs/performance.md,
# "The rule-engine redesign, side by side"): whole processes (`isubd stencils`, `isubd
# refine`, the limit table through `refine --normals --evaluator isubd`) timed with
# /usr/bin/time (wall, CPU = user + system, peak RSS), and isubd_bench's build, evaluator
# and limit-build cases; each repetition runs the old build and the new one in turn (which
# goes first alternates). Then checks that both builds wrote the same bytes, and prints
# median [min-max] and new / old per measure. INSTRUCTIONS=1 also counts each process's
# instructions under valgrind (REPETITIONS may then be 0).
#
#   [OMP_NUM_THREADS=N] [INSTRUCTIONS=1] bench/side_by_side.sh OLD_BUILD_DIR NEW_BUILD_DIR [REPETITIONS] [WORK_DIR]
#
# Each build dir needs the targets isubd_cli and isubd_bench (Release). The meshes are this
# checkout's assets/; OMP_NUM_THREADS defaults to 2. Raw figures go to WORK_DIR/times.tsv
# and WORK_DIR/bench-*.json.
set -euo pipefail

if [[ $# -lt 2 ]]; then
    sed -n '2,14p' "$0" >&2
    exit 2
fi
declare -A dirs
dirs[old]=$(cd "$1" && pwd)
dirs[new]=$(cd "$2" && pwd)
reps=${3:-5}
work=${4:-$(mktemp -d /tmp/side-by-side.XXXXXX)}
mkdir -p "$work"
assets=$(cd "$(dirname "$0")/../assets" && pwd)
mesh=$assets/closed-valences-1k.obj
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}

# name | arguments of the isubd executable (OUT is replaced by the output path)
cases=(
    "stencils-kobbelt-4|stencils $mesh --scheme kobbelt --levels 4 -o OUT"
    "stencils-ternary-3|stencils $mesh --scheme lagrange --arity 3 --levels 3 -o OUT"
    "refine-kobbelt-4|refine $mesh --scheme kobbelt --levels 4 -o OUT"
    "refine-ternary-3|refine $mesh --scheme lagrange --arity 3 --levels 3 -o OUT"
    "refine-grid512-kobbelt-2|refine grid:512x512 --scheme kobbelt --levels 2 -o OUT"
    "limit-kobbelt-4|refine $mesh --scheme kobbelt --levels 4 --normals --evaluator isubd -o OUT"
)
# (BM_Build and BM_Eval names end in /min_time:0.500.)
filter='BM_Build/(kobbelt/4|lagrange-2ary-4pt/4|lagrange-3ary-4pt-irregular/2)/min'
filter+='|BM_Eval/isubd(-2t)?/(kobbelt/4|lagrange-2ary-4pt/4|lagrange-3ary-4pt-irregular/2)/min'
filter+='|BM_LimitBuild/isubd/valences1k/[34]$'

times=$work/times.tsv
: >"$times"
run_case() { # build-label build-dir case
    local label=$1 dir=$2 name=${3%%|*} args=${3#*|}
    local ext=obj
    [[ $name == stencils-* ]] && ext=bin
    local out=$work/$name.$label.$ext
    # shellcheck disable=SC2086 # the arguments are meant to split
    /usr/bin/time -f "%e %M %U %S" -o "$work/time.txt" "$dir/isubd" ${args//OUT/$out} 2>/dev/null
    echo -e "$name\t$label\t$(tr ' ' '\t' <"$work/time.txt")" >>"$times"
}
run_bench() { # build-label build-dir repetition
    "$2/bench/isubd_bench" --benchmark_filter="$filter" --benchmark_format=json \
        >"$work/bench-$1-$3.json"
}

for ((r = 1; r <= reps; ++r)); do
    if ((r % 2)); then order=(old new); else order=(new old); fi
    echo "repetition $r of $reps" >&2
    for c in "${cases[@]}"; do
        for o in "${order[@]}"; do
            run_case "$o" "${dirs[$o]}" "$c"
        done
    done
    for o in "${order[@]}"; do
        run_bench "$o" "${dirs[$o]}" "$r"
    done
done

# Optionally, instructions (valgrind's count, one thread): the same in every run, whatever
# else the machine does, where the times above move by 10-30 % on a busy VM. It counts
# work, not time: page faults and cache misses, which dominate large builds here, are not in it.
if [[ ${INSTRUCTIONS:-0} == 1 ]]; then
    echo "== instructions (valgrind --tool=cachegrind, OMP_NUM_THREADS=1)"
    echo "| measure | old | new | new / old |"
    echo "|---|---|---|---|"
    for c in "${cases[@]}"; do
        name=${c%%|*} args=${c#*|}
        ext=obj
        [[ $name == stencils-* ]] && ext=bin
        counts=()
        for o in old new; do
            # shellcheck disable=SC2086 # the arguments are meant to split
            OMP_NUM_THREADS=1 valgrind --tool=cachegrind --cache-sim=no \
                --cachegrind-out-file=/dev/null "${dirs[$o]}/isubd" \
                ${args//OUT/$work/$name.$o.$ext} 2>"$work/valgrind.txt"
            counts+=("$(sed -n 's/.*I *refs: *//p' "$work/valgrind.txt" | tr -d ,)")
        done
        echo "| $name | ${counts[0]} | ${counts[1]} |" \
            "$(python3 -c "print(f'{${counts[1]} / ${counts[0]}:.3f}')") |"
    done
fi

echo "== same bytes (cmp of the last outputs)"
for c in "${cases[@]}"; do
    name=${c%%|*}
    for f in "$work/$name".old.*; do
        if cmp -s "$f" "${f/.old./.new.}"; then
            echo "identical  $name ($(stat -c %s "$f") bytes)"
        else
            echo "DIFFERENT  $name"
        fi
    done
done

[[ -s $times ]] || exit 0
python3 - "$work" <<'EOF'
import glob, json, os, statistics, sys
from collections import defaultdict
work = sys.argv[1]
wall, peak, cpu, bench, benchcpu = (defaultdict(list) for _ in range(5))
for line in open(os.path.join(work, "times.tsv")):
    name, label, seconds, kb, user, system = line.split()
    wall[name, label].append(float(seconds))
    peak[name, label].append(int(kb))
    cpu[name, label].append(float(user) + float(system))
for path in sorted(glob.glob(os.path.join(work, "bench-*.json"))):
    label = os.path.basename(path).split("-")[1]
    for b in json.load(open(path))["benchmarks"]:
        bench[b["name"], label].append(b["real_time"])
        benchcpu[b["name"], label].append(b["cpu_time"])

def row(measure, unit, values):
    o, n = values[measure, "old"], values[measure, "new"]
    fmt = lambda v: f"{statistics.median(v):.4g} [{min(v):.4g}-{max(v):.4g}]"
    ratio = statistics.median(n) / statistics.median(o)
    print(f"| {measure} | {unit} | {len(o)} / {len(n)} | {fmt(o)} | {fmt(n)} | {ratio:.2f} |")

print("\n| measure | unit | runs old / new | old median [min-max] | new median [min-max] | new / old |")
print("|---|---|---|---|---|---|")
for name in dict.fromkeys(k[0] for k in wall):
    row(name, "s", wall)
    row(name, "s CPU", cpu)
for name in dict.fromkeys(k[0] for k in peak):
    row(name, "KB peak", peak)
for name in dict.fromkeys(k[0] for k in bench):
    row(name, "ms", bench)
    row(name, "ms CPU, main thread", benchcpu)
EOF
echo "raw figures: $work" >&2
