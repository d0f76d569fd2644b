// Stencil table build and evaluation: isubd's schemes against OpenSubdiv's Catmull-Clark
// tables, on the same 64 x 64 open grid, in the same run. Report ratios, not seconds
// (docs/performance.md).
//
//   BM_Build/<scheme>/<level>             table build, topology refinement included
//   BM_Eval/<evaluator>/<scheme>/<level>  one evaluation of xyz positions (osd-cpu, osd-omp,
//                                         isubd on 1 thread, isubd-2t on 2)
//   BM_Triad/<threads>t                   STREAM-like triad: the bandwidth to compare with
//
// kobbelt, catmark-irregular and lagrange-<n>ary-4pt-irregular (the n-ary rules on
// arbitrary topology) run on assets/closed-valences-1k.obj (1,056 quads with vertices of
// valence 3, 5, 6 and 8), the others on the grid. fvarLimitBench.cpp adds the
// face-varying and limit tables.

#include "fvarLimitBench.h"

#include "isubd/far/farTopology.h"
#include "isubd/far/refiner.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/shapes.h"
#include "isubd/osd/stencilEvaluator.h"
#include "isubd/stencils/schemeRegistry.h"

#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/osd/cpuEvaluator.h>
#include <opensubdiv/osd/cpuVertexBuffer.h>
#include <opensubdiv/osd/ompEvaluator.h>

#include <benchmark/benchmark.h>

#include <malloc.h>

#include <map>
#include <memory>
#include <string>

namespace Far = OpenSubdiv::Far;
namespace Osd = OpenSubdiv::Osd;

namespace {

const isubd::io::PolygonMesh& Grid() {
    static const isubd::io::PolygonMesh mesh = isubd::io::CreateGrid(64, 64);
    return mesh;
}

// A closed mesh with isolated vertices of valence 3, 5, 6 and 8 (1,056 quads).
const isubd::io::PolygonMesh& Irregular() {
    static const isubd::io::PolygonMesh mesh =
        isubd::io::ReadMesh(std::string(ISUBD_ASSETS) + "/closed-valences-1k.obj");
    return mesh;
}

// Kobbelt, the n-ary schemes on arbitrary topology (names ending in -irregular) and their
// Catmull-Clark comparison run on the irregular mesh, the others on the grid.
bool OnIrregular(const std::string& scheme) {
    const std::string suffix = "-irregular";
    return scheme == "kobbelt" ||
           (scheme.size() > suffix.size() &&
            scheme.compare(scheme.size() - suffix.size(), suffix.size(), suffix) == 0);
}

const isubd::io::PolygonMesh& MeshFor(const std::string& scheme) {
    return OnIrregular(scheme) ? Irregular() : Grid();
}

// Any table Osd evaluates: isubd's subclass or OpenSubdiv's own.
using TablePtr = std::shared_ptr<const Far::StencilTable>;

std::shared_ptr<const Far::StencilTable> BuildCatmark(const isubd::io::PolygonMesh& mesh,
                                                      int level) {
    OpenSubdiv::Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(OpenSubdiv::Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    std::unique_ptr<Far::TopologyRefiner> refiner =
        isubd::far::CreateFarTopologyRefiner(mesh.topology, OpenSubdiv::Sdc::SCHEME_CATMARK, sdc);
    refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(level));
    Far::StencilTableFactory::Options options;
    options.generateIntermediateLevels = false;
    options.factorizeIntermediateLevels = true;
    options.generateOffsets = true;
    return TablePtr(Far::StencilTableFactory::Create(*refiner, options));
}

std::shared_ptr<const Far::StencilTable> BuildIsubd(const isubd::stencils::SchemeOptions& o,
                                                    const isubd::io::PolygonMesh& mesh, int level) {
    std::unique_ptr<isubd::stencils::Scheme> scheme = isubd::stencils::CreateScheme(o);
    std::unique_ptr<isubd::far::Refiner> refiner =
        isubd::far::Refiner::Create(*scheme, mesh.topology);
    isubd::far::StencilTableFactory::Options options;
    options.maxLevel = level;
    options.generateIntermediateLevels = false;
    refiner->RefineUniform(level);
    auto result = isubd::far::StencilTableFactory::Create(*refiner, options);
    return TablePtr(std::move(result.table));
}

std::shared_ptr<const Far::StencilTable> Build(const std::string& scheme, int level) {
    if (scheme.rfind("catmark", 0) == 0) {
        return BuildCatmark(MeshFor(scheme), level);
    }
    isubd::stencils::SchemeOptions o;
    if (scheme == "kobbelt") {
        o.name = "kobbelt";
    } else {
        // lagrange-<n>ary-4pt[-irregular]
        o.arity[0] = o.arity[1] = std::stoi(scheme.substr(std::string("lagrange-").size()));
    }
    return BuildIsubd(o, MeshFor(scheme), level);
}

// Tables are built once per (scheme, level) for the evaluation benchmarks.
TablePtr CachedTable(const std::string& scheme, int level) {
    static std::map<std::pair<std::string, int>, TablePtr> cache;
    TablePtr& t = cache[{scheme, level}];
    if (!t) {
        t = Build(scheme, level);
    }
    return t;
}

void SetCounters(benchmark::State& state, const Far::StencilTable& table) {
    const double weights = static_cast<double>(table.GetControlIndices().size());
    state.counters["stencils"] = table.GetNumStencils();
    state.counters["weights"] = weights;
    state.counters["table_bytes"] = table.GetNumStencils() * 8.0 + weights * 8.0;
}

void BM_Build(benchmark::State& state, const std::string& scheme, int level) {
    TablePtr table;
    for (auto _ : state) {
        // Every build starts from the same heap state: memory freed by earlier benchmarks
        // goes back to the system first. Otherwise whichever build runs later reuses warm
        // pages (first touches of fresh pages are a large part of building big tables).
        state.PauseTiming();
        table.reset();
        malloc_trim(0);
        state.ResumeTiming();
        table = Build(scheme, level);
        benchmark::DoNotOptimize(table.get());
    }
    SetCounters(state, *table);
}

void BM_Eval(benchmark::State& state, const std::string& evaluator, const std::string& scheme,
             int level) {
    TablePtr table = CachedTable(scheme, level);
    const int numControl = table->GetNumControlVertices();
    std::unique_ptr<Osd::CpuVertexBuffer> src(Osd::CpuVertexBuffer::Create(3, numControl));
    std::unique_ptr<Osd::CpuVertexBuffer> dst(
        Osd::CpuVertexBuffer::Create(3, table->GetNumStencils()));
    std::vector<float> control;
    for (const auto& p : MeshFor(scheme).points) {
        control.insert(control.end(), {float(p[0]), float(p[1]), float(p[2])});
    }
    src->UpdateData(control.data(), 0, numControl);
    const Osd::BufferDescriptor desc(0, 3, 3);
    for (auto _ : state) {
        if (evaluator == "osd-omp") {
            Osd::OmpEvaluator::EvalStencils(src.get(), desc, dst.get(), desc, table.get());
        } else if (evaluator == "isubd" || evaluator == "isubd-2t") {
            isubd::osd::StencilEvaluator::EvalStencils(src.get(), desc, dst.get(), desc,
                                                       table.get(), evaluator == "isubd" ? 1 : 2);
        } else {
            Osd::CpuEvaluator::EvalStencils(src.get(), desc, dst.get(), desc, table.get());
        }
        benchmark::DoNotOptimize(dst->BindCpuBuffer());
        benchmark::ClobberMemory();
    }
    SetCounters(state, *table);
    // Bytes an evaluation moves at least: the table once, the output once.
    const double bytes = state.counters["table_bytes"] + table->GetNumStencils() * 12.0;
    state.SetBytesProcessed(static_cast<int64_t>(bytes) * state.iterations());
}

// The binary 4-point level-4 table as per-level (cascading) tables, and in double.
isubd::far::StencilTableFactory::Result BuildVariant(bool perLevel, bool isDouble) {
    isubd::stencils::SchemeOptions o;
    auto scheme = isubd::stencils::CreateScheme(o);
    auto refiner = isubd::far::Refiner::Create(*scheme, Grid().topology);
    isubd::far::StencilTableFactory::Options options;
    options.maxLevel = 4;
    options.generateIntermediateLevels = perLevel;
    options.factorizeIntermediateLevels = !perLevel;
    options.generateDoubleTable = isDouble;
    refiner->RefineUniform(options.maxLevel);
    return isubd::far::StencilTableFactory::Create(*refiner, options);
}

// Per-level tables: each level reads the levels before it from one buffer, in order.
void BM_EvalPerLevel(benchmark::State& state, const std::string& evaluator) {
    static const auto tables = BuildVariant(true, false);
    const auto& t = *tables.table;
    const int numControl = t.GetNumControlVertices();
    std::vector<float> buffer(3 * static_cast<std::size_t>(numControl + t.GetNumStencils()), 0.0f);
    for (int i = 0; i < numControl; ++i) {
        for (int c = 0; c < 3; ++c) {
            buffer[3 * i + c] = static_cast<float>(Grid().points[i][c]);
        }
    }
    const Osd::BufferDescriptor src(0, 3, 3);
    const auto& levels = t.GetLayout().levelBegin;
    for (auto _ : state) {
        for (std::size_t l = 0; l + 1 < levels.size(); ++l) {
            const Osd::BufferDescriptor dst(3 * (numControl + levels[l]), 3, 3);
            if (evaluator == "osd-cpu") {
                Osd::CpuEvaluator::EvalStencils(
                    buffer.data(), src, buffer.data(), dst, &t.GetSizes()[0], &t.GetOffsets()[0],
                    &t.GetControlIndices()[0], &t.GetWeights()[0], levels[l], levels[l + 1]);
            } else {
                isubd::osd::StencilEvaluator::EvalStencils(
                    buffer.data(), src, buffer.data(), dst, &t.GetSizes()[0], &t.GetOffsets()[0],
                    &t.GetControlIndices()[0], &t.GetWeights()[0], levels[l], levels[l + 1],
                    evaluator == "isubd" ? 1 : 2);
            }
        }
        benchmark::DoNotOptimize(buffer.data());
        benchmark::ClobberMemory();
    }
    SetCounters(state, t);
    const double bytes = state.counters["table_bytes"] + t.GetNumStencils() * 12.0;
    state.SetBytesProcessed(static_cast<int64_t>(bytes) * state.iterations());
}

// The factorized table in double precision (Osd evaluates float tables only).
void BM_EvalDouble(benchmark::State& state, int threads) {
    static const auto tables = BuildVariant(false, true);
    const auto& t = *tables.tableDouble;
    std::vector<double> control, out(3 * static_cast<std::size_t>(t.GetNumStencils()));
    for (const auto& p : Grid().points) {
        control.insert(control.end(), {p[0], p[1], p[2]});
    }
    const Osd::BufferDescriptor desc(0, 3, 3);
    for (auto _ : state) {
        isubd::osd::StencilEvaluator::EvalStencils(
            control.data(), desc, out.data(), desc, &t.GetSizes()[0], &t.GetOffsets()[0],
            &t.GetControlIndices()[0], &t.GetWeights()[0], 0, t.GetNumStencils(), threads);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    const double weights = static_cast<double>(t.GetNumWeights());
    state.counters["stencils"] = t.GetNumStencils();
    state.counters["weights"] = weights;
    state.counters["table_bytes"] = t.GetNumStencils() * 8.0 + weights * 12.0;
    state.SetBytesProcessed(
        static_cast<int64_t>(state.counters["table_bytes"] + t.GetNumStencils() * 24.0) *
        state.iterations());
}

// STREAM's triad a = b + s c on arrays far larger than the caches: the bandwidth every
// evaluation figure is compared with. Bytes: three arrays of floats per pass.
void BM_Triad(benchmark::State& state, int threads) {
    const std::size_t n = std::size_t(1) << 25; // 128 MiB per array
    std::vector<float> a(n, 0.0f), b(n, 1.0f), c(n, 2.0f);
    const long long count = static_cast<long long>(n);
    for (auto _ : state) {
#pragma omp parallel for num_threads(threads) schedule(static)
        for (long long i = 0; i < count; ++i) {
            a[i] = b[i] + 3.0f * c[i];
        }
        benchmark::DoNotOptimize(a.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<int64_t>(3 * n * sizeof(float)) * state.iterations());
}

void RegisterAll() {
    for (const char* evaluator : {"osd-cpu", "isubd", "isubd-2t"}) {
        benchmark::RegisterBenchmark(
            ("BM_Eval/" + std::string(evaluator) + "/lagrange-2ary-4pt-perlevel/4").c_str(),
            BM_EvalPerLevel, std::string(evaluator))
            ->Unit(benchmark::kMillisecond)
            ->MinTime(0.5);
    }
    for (int threads : {1, 2}) {
        benchmark::RegisterBenchmark((std::string("BM_Eval/") +
                                      (threads == 1 ? "isubd" : "isubd-2t") +
                                      "/lagrange-2ary-4pt-double/4")
                                         .c_str(),
                                     BM_EvalDouble, threads)
            ->Unit(benchmark::kMillisecond)
            ->MinTime(0.5);
    }
    for (int threads : {1, 2}) {
        benchmark::RegisterBenchmark(("BM_Triad/" + std::to_string(threads) + "t").c_str(),
                                     BM_Triad, threads)
            ->Unit(benchmark::kMillisecond)
            ->MinTime(0.5);
    }
    const std::pair<const char*, std::vector<int>> schemes[] = {
        {"lagrange-2ary-4pt", {1, 2, 3, 4}},
        {"lagrange-3ary-4pt", {2, 3}},
        {"catmark", {3, 4}},
        {"kobbelt", {3, 4}},
        {"catmark-irregular", {3, 4}},
        {"lagrange-3ary-4pt-irregular", {2}},
        {"lagrange-4ary-4pt-irregular", {2}}};
    for (const auto& [scheme, levels] : schemes) {
        for (int level : levels) {
            const std::string s = scheme, l = std::to_string(level);
            benchmark::RegisterBenchmark(("BM_Build/" + s + "/" + l).c_str(), BM_Build, s, level)
                ->Unit(benchmark::kMillisecond)
                ->MinTime(0.5);
            for (const char* evaluator : {"osd-cpu", "osd-omp", "isubd", "isubd-2t"}) {
                benchmark::RegisterBenchmark(
                    ("BM_Eval/" + std::string(evaluator) + "/" + s + "/" + l).c_str(), BM_Eval,
                    std::string(evaluator), s, level)
                    ->Unit(benchmark::kMillisecond)
                    ->MinTime(0.5);
            }
        }
    }
}

} // namespace

int main(int argc, char** argv) {
    RegisterAll();
    isubd_bench::RegisterFVarLimitBenchmarks();
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
