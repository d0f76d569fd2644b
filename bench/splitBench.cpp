// The split level of a triangle mesh next to a Kobbelt level, in process, on the scan-like
// 72,200-triangle mesh of scanMesh.h (docs/performance.md, "The split level"):
//
//   BM_SplitLevel/<smooth|linear>/<threads>t   Refiner::Create and RefineOneShot to level 1:
//                                              the split alone (3 quads per triangle)
//   BM_KobbeltLevel/<threads>t                 the same for one Kobbelt level of the split
//                                              mesh's 216,600 quads
//
// Each runs from the mesh's topology and points to the level's points, topology included;
// s_per_vertex is the time per output vertex, the figure to compare across the two. Linked
// with the isubd executable's heap policy (src/cli/heap.cpp), as the CLI refines.

#include "scanMesh.h"

#include "isubd/far/oneShotRefinement.h"
#include "isubd/far/refiner.h"
#include "isubd/stencils/kobbelt.h"
#include "isubd/stencils/polygonSplit.h"

#include <benchmark/benchmark.h>

#include <omp.h>

#include <string>

namespace {

using isubd::far::Refiner;
using isubd::io::PolygonMesh;

const PolygonMesh& Scan() {
    static const PolygonMesh mesh = isubd_bench::ScanMesh();
    return mesh;
}

// The scan after its smooth split, as an all-quad mesh of its own.
const PolygonMesh& SplitScan() {
    static const PolygonMesh mesh = [] {
        const isubd::topology::SplitMesh split =
            isubd::stencils::SplitPolygons(Scan().topology, 1.0);
        PolygonMesh m;
        m.topology = split.mesh;
        m.points.resize(split.rows.offsets.size() - 1);
        for (std::size_t v = 0; v + 1 < split.rows.offsets.size(); ++v) {
            m.points[v].Clear();
            for (int k = split.rows.offsets[v]; k < split.rows.offsets[v + 1]; ++k) {
                m.points[v].AddWithWeight(Scan().points[split.rows.indices[k]],
                                          split.rows.weights[k]);
            }
        }
        return m;
    }();
    return mesh;
}

// One level from `mesh`: its first refined level (the split on triangles, a Kobbelt level on
// quads) under `rule`.
void RunLevel(benchmark::State& state, const PolygonMesh& mesh, isubd::far::SplitRule rule,
              int threads) {
    omp_set_num_threads(threads);
    const isubd::stencils::Kobbelt scheme(1.0);
    auto run = [&] {
        std::unique_ptr<Refiner> refiner = Refiner::Create(scheme, mesh.topology, nullptr, rule);
        isubd::far::OneShotOptions options;
        // The linear split is the refiner's level 0 (not counted as a level): level 0 of a
        // triangle mesh is the split under either rule.
        options.maxLevel = mesh.topology.faceSizes.front() == 4 ? 1 : 0;
        const std::vector<isubd::stencils::Point3d> p =
            isubd::far::RefineOneShot(*refiner, mesh.points, options);
        benchmark::DoNotOptimize(p.data());
        return p.size();
    };
    // One run untimed: the first grows the heap (page faults), which later runs reuse and
    // bench/refineBench.cpp's whole processes count.
    std::size_t out = run();
    for (auto _ : state) {
        out = run();
    }
    state.counters["vertices_out"] = double(out);
    state.counters["s_per_vertex"] = benchmark::Counter(
        double(out), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    omp_set_num_threads(omp_get_num_procs());
}

void Register() {
    for (int threads : {1, 2}) {
        const std::string t = "/" + std::to_string(threads) + "t";
        for (const auto& [name, rule] : {std::pair{"smooth", isubd::far::SplitRule::Smooth},
                                         std::pair{"linear", isubd::far::SplitRule::Linear}}) {
            benchmark::RegisterBenchmark(
                ("BM_SplitLevel/" + std::string(name) + t).c_str(),
                [rule = rule, threads](benchmark::State& s) { RunLevel(s, Scan(), rule, threads); })
                ->Unit(benchmark::kMillisecond)
                ->MinTime(0.5);
        }
        benchmark::RegisterBenchmark(("BM_KobbeltLevel" + t).c_str(),
                                     [threads](benchmark::State& s) {
                                         RunLevel(s, SplitScan(), isubd::far::SplitRule::Smooth,
                                                  threads);
                                     })
            ->Unit(benchmark::kMillisecond)
            ->MinTime(0.5);
    }
}

} // namespace

int main(int argc, char** argv) {
    Register();
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
