// Scheme construction: stencils::CreateScheme for Kobbelt (omega = 1), the ternary and
// quaternary 4-point schemes and the binary 6-point grid scheme (docs/performance.md).
//
//   BM_CreateScheme/<scheme>/first   a scheme whose rules no other scheme holds: they are
//                                    derived (exact masks, derivative masks, size series)
//   BM_CreateScheme/<scheme>/repeat  the same parameters again: the rules come from
//                                    stencils/rulesCache.h, shared with the schemes before
//
// The cache keeps the most recent few dozen rules and has no API to empty it, so "first"
// pushes the scheme's rules out before each creation (not timed) by creating enough schemes
// of parameters never used before: 4-point schemes of fresh tensions, each of which fills
// both caches (the grid rules and the arbitrary-topology rules that they hold). About one
// timed creation in 32 also pays the cache emptying itself (it does so when full).

#include "isubd/mask/rational.h"
#include "isubd/stencils/schemeRegistry.h"

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <utility>

namespace {

using isubd::stencils::Scheme;
using isubd::stencils::SchemeOptions;

SchemeOptions Options(const std::string& scheme) {
    SchemeOptions o;
    if (scheme == "kobbelt") {
        o.name = "kobbelt";
        o.omega = isubd::mask::Rational(1);
    } else if (scheme == "lagrange-3ary-4pt") {
        o.arity[0] = o.arity[1] = 3;
    } else if (scheme == "lagrange-4ary-4pt") {
        o.arity[0] = o.arity[1] = 4;
    } else if (scheme == "lagrange-2ary-6pt") {
        o.points[0] = o.points[1] = 6;
    }
    return o;
}

// More schemes of new parameters than the cache keeps (rulesCache.h: it empties itself at
// 32), so that the next creation derives its rules again. The tensions are never repeated:
// -1/16 - k / 2^24 for a k that only grows (exact in a double).
void PushOutCachedRules() {
    static long long next = 0;
    for (int i = 0; i < 40; ++i) {
        SchemeOptions o;
        o.tensions[0] = {isubd::mask::Rational(-1.0 / 16 - static_cast<double>(++next) / 16777216)};
        benchmark::DoNotOptimize(isubd::stencils::CreateScheme(o).get());
    }
}

void BM_CreateScheme(benchmark::State& state, const std::string& scheme, bool first) {
    const SchemeOptions o = Options(scheme);
    std::unique_ptr<Scheme> kept = isubd::stencils::CreateScheme(o); // "repeat" shares these
    std::unique_ptr<Scheme> created;
    for (auto _ : state) {
        if (first) {
            state.PauseTiming();
            kept.reset();
            created.reset();
            PushOutCachedRules();
            state.ResumeTiming();
        }
        created = isubd::stencils::CreateScheme(o);
        benchmark::DoNotOptimize(created.get());
    }
    state.SetLabel(created->GetName());
}

void RegisterAll() {
    for (const char* scheme :
         {"kobbelt", "lagrange-3ary-4pt", "lagrange-4ary-4pt", "lagrange-2ary-6pt"}) {
        for (const bool first : {true, false}) {
            const std::string name =
                std::string("BM_CreateScheme/") + scheme + (first ? "/first" : "/repeat");
            benchmark::internal::Benchmark* b =
                benchmark::RegisterBenchmark(name.c_str(), BM_CreateScheme, scheme, first)
                    ->Unit(benchmark::kMicrosecond);
            if (first) {
                // Each iteration also creates 40 schemes untimed: bound the count.
                b->Iterations(50);
            }
        }
    }
}

// Registered before main, which benchmark::benchmark_main provides.
[[maybe_unused]] const bool registered = (RegisterAll(), true);

} // namespace
