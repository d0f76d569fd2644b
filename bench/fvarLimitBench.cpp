// Face-varying (UV) and limit stencil tables: isubd's schemes against OpenSubdiv's
// Catmull-Clark tables on the same meshes, in the same run. Report ratios, not seconds
// (docs/performance.md, "Face-varying and limit tables").
//
//   BM_FVarBuild/<isubd|osd>/<mesh>/<level>    the factorized UV table of the last level,
//                                              refiners included
//   BM_FVarEval/<table>-<evaluator>/<mesh>/<level>   one evaluation of the UVs (2 floats)
//   BM_LimitBuild/<isubd|osd>/<mesh>/<level>   limit stencils (position, du, dv): isubd one per
//                                              vertex of the level, OpenSubdiv one per point
//                                              of the same (u,v) grid on every ptex face
//   BM_LimitBuild/isubdloc/<mesh>/<level>      isubd's location factory at OpenSubdiv's points
//   BM_LimitEval/<table>-<evaluator>/<mesh>/<level>  one evaluation of xyz, du and dv
//   BM_LocationBuild/<isubd|osd>/<mesh>        limit stencils at 100k random (face, s, t),
//                                              the same on both sides (issue 30), refiners
//                                              included; isubd at tolerance 1e-6 (on grid316
//                                              about one location per face, next to
//                                              boundaries too)
//   BM_LocationEval/<table>/<mesh>/<evaluator>  one evaluation of their xyz, du and dv
//
// <table> is isubd, isubdloc or osd, <evaluator> osdcpu (Osd::CpuEvaluator; limits: one pass with
// its du/dv outputs) or isubd (osd::StencilEvaluator, one pass per output; on one thread, but on
// OpenMP's default threads in BM_LocationEval, which like BM_LocationBuild is in real time).
// Meshes: valences1k (assets/closed-valences-1k.obj, Kobbelt; UVs generated per face corner
// in six cube-map charts, with seams between them) and grid316 (316 x 316 open quads, the
// binary 4-point tensor product; UVs per vertex, since the grid schemes take no seams).

#include "fvarLimitBench.h"

#include "isubd/far/limitStencilTableFactory.h"
#include "isubd/far/refiner.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/io/meshIO.h"
#include "isubd/io/shapes.h"
#include "isubd/osd/stencilEvaluator.h"
#include "isubd/stencils/schemeRegistry.h"

#include <opensubdiv/far/ptexIndices.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/osd/cpuEvaluator.h>

#include <benchmark/benchmark.h>

#include <malloc.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace Far = OpenSubdiv::Far;
namespace Osd = OpenSubdiv::Osd;
namespace Sdc = OpenSubdiv::Sdc;
using isubd::io::PolygonMesh;

namespace {

// OpenSubdiv's adaptive isolation level for its limit tables (Gregory end caps at the
// irregular vertices, as Far::LimitStencilTableFactory makes them when given no patch table).
constexpr int kIsolationLevel = 2;
// isubd's location tables' tolerance, in units of the ptex face's size.
constexpr double kLocationTolerance = 1e-6;

struct BenchMesh {
    PolygonMesh mesh; // with uvs and topology.fvarChannels[0]
    isubd::stencils::SchemeOptions scheme;
};

// Six charts by the dominant axis of each face's normal (Newell), each projected onto the
// other two axes and placed in its own tile of a 3 x 2 atlas: a value per (vertex, chart),
// so edges between faces of different charts are seams.
void AddCubeMapUVs(PolygonMesh& m) {
    std::array<double, 3> lo{m.points[0][0], m.points[0][1], m.points[0][2]}, hi = lo;
    for (const auto& p : m.points) {
        for (int d = 0; d < 3; ++d) {
            lo[d] = std::min(lo[d], p[d]);
            hi[d] = std::max(hi[d], p[d]);
        }
    }
    isubd::topology::FVarChannel channel;
    std::vector<int> valueOf(m.points.size() * 6, -1);
    int corner = 0;
    for (int size : m.topology.faceSizes) {
        const int* fv = &m.topology.faceVertices[std::size_t(corner)];
        double n[3] = {0, 0, 0};
        for (int k = 0; k < size; ++k) {
            const auto& a = m.points[std::size_t(fv[k])];
            const auto& b = m.points[std::size_t(fv[(k + 1) % size])];
            for (int d = 0; d < 3; ++d) {
                n[d] += (a[(d + 1) % 3] - b[(d + 1) % 3]) * (a[(d + 2) % 3] + b[(d + 2) % 3]);
            }
        }
        int axis = 0;
        for (int d = 1; d < 3; ++d) {
            axis = std::fabs(n[d]) > std::fabs(n[axis]) ? d : axis;
        }
        const int chart = 2 * axis + (n[axis] < 0 ? 1 : 0);
        for (int k = 0; k < size; ++k) {
            int& value = valueOf[std::size_t(fv[k]) * 6 + std::size_t(chart)];
            if (value < 0) {
                value = channel.numValues++;
                const auto& p = m.points[std::size_t(fv[k])];
                const int a = (axis + 1) % 3, b = (axis + 2) % 3;
                const int column = chart % 3, row = chart / 3; // the charts' 3 x 2 layout
                m.uvs.push_back({(column + (p[a] - lo[a]) / (hi[a] - lo[a])) / 3.0,
                                 (row + (p[b] - lo[b]) / (hi[b] - lo[b])) / 2.0});
            }
            channel.valueIndices.push_back(value);
        }
        corner += size;
    }
    m.topology.fvarChannels = {channel};
}

BenchMesh CreateValences1k() {
    BenchMesh b;
    b.mesh = isubd::io::ReadMesh(std::string(ISUBD_ASSETS) + "/closed-valences-1k.obj");
    AddCubeMapUVs(b.mesh);
    b.scheme.name = "kobbelt";
    return b;
}

BenchMesh CreateGrid316() {
    BenchMesh b;
    const int n = 316;
    b.mesh = isubd::io::CreateGrid(n, n);
    for (const auto& p : b.mesh.points) {
        b.mesh.uvs.push_back({p[0] / n, p[1] / n});
    }
    isubd::topology::FVarChannel channel;
    channel.numValues = static_cast<int>(b.mesh.uvs.size());
    channel.valueIndices = b.mesh.topology.faceVertices;
    b.mesh.topology.fvarChannels = {channel};
    return b; // the default SchemeOptions: lagrange, binary 4-point
}

const BenchMesh& GetMesh(const std::string& name) {
    static const std::map<std::string, std::function<BenchMesh()>> makers = {
        {"valences1k", CreateValences1k}, {"grid316", CreateGrid316}};
    static std::map<std::string, BenchMesh> meshes;
    auto it = meshes.find(name);
    if (it == meshes.end()) {
        it = meshes.emplace(name, makers.at(name)()).first;
    }
    return it->second;
}

// Catmull-Clark on the same faces, with the UV channel when asked; boundaries as isubd's
// (edges only) and UVs smooth everywhere, seams included (FVarLinear::None).
std::unique_ptr<Far::TopologyRefiner> CreateCatmark(const PolygonMesh& m, bool withUVs) {
    const isubd::topology::FVarChannel& uv = m.topology.fvarChannels.at(0);
    Far::TopologyDescriptor::FVarChannel channel;
    channel.numValues = uv.numValues;
    channel.valueIndices = uv.valueIndices.data();
    Far::TopologyDescriptor desc;
    desc.numVertices = m.topology.numVertices;
    desc.numFaces = m.topology.GetNumFaces();
    desc.numVertsPerFace = m.topology.faceSizes.data();
    desc.vertIndicesPerFace = m.topology.faceVertices.data();
    desc.numFVarChannels = withUVs ? 1 : 0;
    desc.fvarChannels = withUVs ? &channel : nullptr;
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    sdc.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_NONE);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::unique_ptr<Far::TopologyRefiner> refiner(
        Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
    if (!refiner) {
        throw std::runtime_error("Far refused the benchmark mesh");
    }
    return refiner;
}

using TablePtr = std::shared_ptr<const Far::StencilTable>;
using LimitTablePtr = std::shared_ptr<const Far::LimitStencilTable>;

TablePtr BuildFVar(const std::string& side, const BenchMesh& b, int level) {
    if (side == "osd") {
        std::unique_ptr<Far::TopologyRefiner> refiner = CreateCatmark(b.mesh, true);
        refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(level));
        Far::StencilTableFactory::Options options;
        options.interpolationMode = Far::StencilTableFactory::INTERPOLATE_FACE_VARYING;
        options.fvarChannel = 0;
        options.generateIntermediateLevels = false;
        options.factorizeIntermediateLevels = true;
        options.generateOffsets = true;
        return TablePtr(Far::StencilTableFactory::Create(*refiner, options));
    }
    std::unique_ptr<isubd::stencils::Scheme> scheme = isubd::stencils::CreateScheme(b.scheme);
    std::unique_ptr<isubd::far::Refiner> refiner = isubd::far::Refiner::CreateFaceVarying(
        *scheme, b.mesh.topology, 0, isubd::topology::FVarLinear::None);
    refiner->RefineUniform(level);
    isubd::far::StencilTableFactory::Options options;
    options.maxLevel = level;
    options.generateIntermediateLevels = false;
    return TablePtr(isubd::far::StencilTableFactory::Create(*refiner, options).table);
}

// The vertices of a uniform level L inside each quad, (i, j) / 2^L for i, j < 2^L: one
// location array per face of an all-quad mesh (ptex face f is face f on both sides).
struct GridPoints {
    std::vector<float> s, t;
    explicit GridPoints(int level) {
        const int n = 1 << level;
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                s.push_back(float(i) / float(n));
                t.push_back(float(j) / float(n));
            }
        }
    }
    template <class ARRAY>
    std::vector<ARRAY> GetArrays(int numFaces) const {
        std::vector<ARRAY> arrays(static_cast<std::size_t>(numFaces));
        for (int f = 0; f < numFaces; ++f) {
            ARRAY& a = arrays[std::size_t(f)];
            a.ptexIdx = f;
            a.numLocations = static_cast<int>(s.size());
            a.s = s.data();
            a.t = t.data();
        }
        return arrays;
    }
};

// side: osd (Far's factory at the grid points), isubd (isubd's one stencil per vertex of
// the level) or isubdloc (isubd's location factory at Far's grid points).
LimitTablePtr BuildLimit(const std::string& side, const BenchMesh& b, int level) {
    const GridPoints points(level);
    const int numFaces = b.mesh.GetNumFaces();
    if (side == "osd") {
        std::unique_ptr<Far::TopologyRefiner> refiner = CreateCatmark(b.mesh, false);
        refiner->RefineAdaptive(Far::TopologyRefiner::AdaptiveOptions(kIsolationLevel));
        if (Far::PtexIndices(*refiner).GetNumFaces() != numFaces) {
            throw std::runtime_error("OpenSubdiv's ptex faces are not the mesh's faces");
        }
        return LimitTablePtr(Far::LimitStencilTableFactory::Create(
            *refiner, points.GetArrays<Far::LimitStencilTableFactory::LocationArray>(numFaces)));
    }
    std::unique_ptr<isubd::stencils::Scheme> scheme = isubd::stencils::CreateScheme(b.scheme);
    std::unique_ptr<isubd::far::Refiner> refiner =
        isubd::far::Refiner::Create(*scheme, b.mesh.topology);
    if (side == "isubdloc") {
        isubd::far::LimitStencilTableFactory::LocationOptions options;
        options.tolerance = kLocationTolerance;
        return LimitTablePtr(
            isubd::far::LimitStencilTableFactory::Create(
                *refiner,
                points.GetArrays<isubd::far::LimitStencilTableFactory::LocationArray>(numFaces),
                options)
                .table);
    }
    isubd::far::LimitStencilTableFactory::Options options;
    options.maxLevel = level;
    return LimitTablePtr(isubd::far::LimitStencilTableFactory::Create(*refiner, options).table);
}

// Tables built once per benchmark name for the evaluation benchmarks.
template <class PTR, class BUILD>
PTR Cached(const std::string& key, BUILD build) {
    static std::map<std::string, PTR> cache;
    PTR& p = cache[key];
    if (!p) {
        p = build();
    }
    return p;
}

// Counters of a table whose entries carry `weightArrays` float weights each; returns its bytes
// (sizes, offsets, indices, weights).
template <class TABLE>
double SetCounters(benchmark::State& state, const TABLE& table, int weightArrays) {
    const double stencils = table.GetNumStencils();
    const double entries = static_cast<double>(table.GetControlIndices().size());
    const double bytes = stencils * 8.0 + entries * (4.0 + 4.0 * weightArrays);
    state.counters["stencils"] = stencils;
    state.counters["weights_per_stencil"] = entries / stencils;
    state.counters["table_bytes"] = bytes;
    return bytes;
}

// Times builds, each from the same heap state (as BM_Build in stencilBench.cpp).
template <class PTR>
PTR TimeBuilds(benchmark::State& state, const std::function<PTR()>& build) {
    PTR table;
    for (auto _ : state) {
        state.PauseTiming();
        table.reset();
        malloc_trim(0);
        state.ResumeTiming();
        table = build();
        benchmark::DoNotOptimize(table.get());
    }
    return table;
}

void BM_FVarBuild(benchmark::State& state, const std::string& side, const std::string& mesh,
                  int level) {
    const BenchMesh& b = GetMesh(mesh);
    TablePtr table = TimeBuilds<TablePtr>(state, [&] { return BuildFVar(side, b, level); });
    SetCounters(state, *table, 1);
}

void BM_LimitBuild(benchmark::State& state, const std::string& side, const std::string& mesh,
                   int level) {
    const BenchMesh& b = GetMesh(mesh);
    LimitTablePtr table =
        TimeBuilds<LimitTablePtr>(state, [&] { return BuildLimit(side, b, level); });
    SetCounters(state, *table, 3);
}

// "isubd-osdcpu": the table's side and the evaluator.
struct EvalPair {
    std::string side, evaluator;
};
EvalPair SplitPair(const std::string& name) {
    const std::size_t dash = name.find('-');
    return {name.substr(0, dash), name.substr(dash + 1)};
}

void BM_FVarEval(benchmark::State& state, const std::string& pair, const std::string& mesh,
                 int level) {
    const EvalPair run = SplitPair(pair);
    const BenchMesh& b = GetMesh(mesh);
    const TablePtr table = Cached<TablePtr>(run.side + "/" + mesh + "/" + std::to_string(level),
                                            [&] { return BuildFVar(run.side, b, level); });
    if (table->GetNumControlVertices() != static_cast<int>(b.mesh.uvs.size())) {
        state.SkipWithError("the UV table is not over the mesh's UVs");
        return;
    }
    std::vector<float> src, dst(2 * std::size_t(table->GetNumStencils()));
    for (const auto& uv : b.mesh.uvs) {
        src.insert(src.end(), {float(uv[0]), float(uv[1])});
    }
    const Osd::BufferDescriptor desc(0, 2, 2);
    const int n = table->GetNumStencils();
    const Far::StencilTable& t = *table;
    for (auto _ : state) {
        if (run.evaluator == "osdcpu") {
            Osd::CpuEvaluator::EvalStencils(src.data(), desc, dst.data(), desc, &t.GetSizes()[0],
                                            &t.GetOffsets()[0], &t.GetControlIndices()[0],
                                            &t.GetWeights()[0], 0, n);
        } else {
            isubd::osd::StencilEvaluator::EvalStencils(
                src.data(), desc, dst.data(), desc, &t.GetSizes()[0], &t.GetOffsets()[0],
                &t.GetControlIndices()[0], &t.GetWeights()[0], 0, n, 1);
        }
        benchmark::DoNotOptimize(dst.data());
        benchmark::ClobberMemory();
    }
    // Bytes an evaluation moves at least: the table once, the output once.
    const double bytes = SetCounters(state, t, 1) + n * 8.0;
    state.SetBytesProcessed(static_cast<int64_t>(bytes) * state.iterations());
}

// Applies a limit table to the mesh's points (float xyz: positions, du, dv) in the
// benchmark's loop: Osd::CpuEvaluator in one call, or isubd's evaluator one pass per output
// on `threads` (0: OpenMP's default, as osd::EvaluateLimitStencils runs it).
void RunLimitEvaluation(benchmark::State& state, const BenchMesh& b,
                        const Far::LimitStencilTable& t, bool osdCpu, int threads) {
    const int n = t.GetNumStencils();
    const std::size_t size = 3 * std::size_t(n);
    std::vector<float> src, p(size), du(size), dv(size);
    for (const auto& x : b.mesh.points) {
        src.insert(src.end(), {float(x[0]), float(x[1]), float(x[2])});
    }
    const Osd::BufferDescriptor desc(0, 3, 3);
    const int* sizes = &t.GetSizes()[0];
    const int* offsets = &t.GetOffsets()[0];
    const int* indices = &t.GetControlIndices()[0];
    const float* weights[3] = {&t.GetWeights()[0], &t.GetDuWeights()[0], &t.GetDvWeights()[0]};
    float* out[3] = {p.data(), du.data(), dv.data()};
    for (auto _ : state) {
        if (osdCpu) {
            Osd::CpuEvaluator::EvalStencils(src.data(), desc, out[0], desc, out[1], desc, out[2],
                                            desc, sizes, offsets, indices, weights[0], weights[1],
                                            weights[2], 0, n);
        } else {
            for (int k = 0; k < 3; ++k) {
                isubd::osd::StencilEvaluator::EvalStencils(src.data(), desc, out[k], desc, sizes,
                                                           offsets, indices, weights[k], 0, n,
                                                           threads);
            }
        }
        benchmark::DoNotOptimize(out);
        benchmark::ClobberMemory();
    }
    const double bytes = SetCounters(state, t, 3) + n * 36.0;
    state.SetBytesProcessed(static_cast<int64_t>(bytes) * state.iterations());
}

void BM_LimitEval(benchmark::State& state, const std::string& pair, const std::string& mesh,
                  int level) {
    const EvalPair run = SplitPair(pair);
    const BenchMesh& b = GetMesh(mesh);
    const LimitTablePtr table =
        Cached<LimitTablePtr>(run.side + "/" + mesh + "/" + std::to_string(level),
                              [&] { return BuildLimit(run.side, b, level); });
    RunLimitEvaluation(state, b, *table, run.evaluator == "osdcpu", 1);
}

// --- Limit stencils at locations (issue 30) ---

constexpr int kNumLocations = 100000;

// Random locations grouped by face, one location array per face that has any (as a renderer
// hands them over); the same floats for both sides. The mesh must be all quads, so that a
// face is one ptex face on both sides.
struct RandomLocations {
    std::vector<float> s, t;
    Far::LimitStencilTableFactory::LocationArrayVec osd;
    std::vector<isubd::far::LimitStencilTableFactory::LocationArray> isubd;
};

const RandomLocations& GetLocations(const std::string& mesh) {
    static std::map<std::string, RandomLocations> cache;
    auto it = cache.find(mesh);
    if (it != cache.end()) {
        return it->second;
    }
    const PolygonMesh& m = GetMesh(mesh).mesh;
    if (!m.topology.IsAllQuads()) {
        throw std::runtime_error("the location benchmark needs an all-quad mesh");
    }
    const int numFaces = m.GetNumFaces();
    std::mt19937 random(30); // fixed: the same locations in every run
    std::uniform_int_distribution<int> face(0, numFaces - 1);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<std::vector<std::array<float, 2>>> perFace(static_cast<std::size_t>(numFaces));
    for (int k = 0; k < kNumLocations; ++k) {
        const int f = face(random);
        const float s = unit(random);
        perFace[std::size_t(f)].push_back({s, unit(random)});
    }
    RandomLocations& r = cache[mesh];
    r.s.reserve(kNumLocations); // no reallocation: the arrays point into them
    r.t.reserve(kNumLocations);
    for (int f = 0; f < numFaces; ++f) {
        const auto& st = perFace[std::size_t(f)];
        if (st.empty()) {
            continue;
        }
        const std::size_t first = r.s.size();
        for (const auto& x : st) {
            r.s.push_back(x[0]);
            r.t.push_back(x[1]);
        }
        Far::LimitStencilTableFactory::LocationArray a;
        a.ptexIdx = f;
        a.numLocations = static_cast<int>(st.size());
        a.s = &r.s[first];
        a.t = &r.t[first];
        r.osd.push_back(a);
        isubd::far::LimitStencilTableFactory::LocationArray b;
        b.ptexIdx = f;
        b.numLocations = a.numLocations;
        b.s = a.s;
        b.t = a.t;
        r.isubd.push_back(b);
    }
    return r;
}

struct LocationTable {
    LimitTablePtr table;
    int deepestLevel = -1, numInterpolated = -1; // isubd only
};

LocationTable BuildLocations(const std::string& side, const std::string& mesh) {
    const BenchMesh& b = GetMesh(mesh);
    const RandomLocations& locations = GetLocations(mesh);
    LocationTable out;
    if (side == "osd") {
        std::unique_ptr<Far::TopologyRefiner> refiner = CreateCatmark(b.mesh, false);
        // As OpenSubdiv's glEvalLimit example: infinitely sharp patches, and (chosen by
        // Create when given no patch table) Gregory basis end caps at irregular vertices.
        Far::TopologyRefiner::AdaptiveOptions adaptive(kIsolationLevel);
        adaptive.useInfSharpPatch = true;
        refiner->RefineAdaptive(adaptive);
        if (Far::PtexIndices(*refiner).GetNumFaces() != b.mesh.GetNumFaces()) {
            throw std::runtime_error("OpenSubdiv's ptex faces are not the mesh's faces");
        }
        Far::LimitStencilTableFactory::Options options;
        options.generate1stDerivatives = true;
        out.table.reset(Far::LimitStencilTableFactory::Create(*refiner, locations.osd, nullptr,
                                                              nullptr, options));
        return out;
    }
    std::unique_ptr<isubd::stencils::Scheme> scheme = isubd::stencils::CreateScheme(b.scheme);
    std::unique_ptr<isubd::far::Refiner> refiner =
        isubd::far::Refiner::Create(*scheme, b.mesh.topology);
    if (isubd::far::LimitStencilTableFactory::GetNumPtexFaces(*refiner) != b.mesh.GetNumFaces()) {
        throw std::runtime_error("isubd's ptex faces are not the mesh's faces");
    }
    isubd::far::LimitStencilTableFactory::LocationOptions options;
    options.tolerance = kLocationTolerance;
    isubd::far::LimitStencilTableFactory::LocationResult r =
        isubd::far::LimitStencilTableFactory::Create(*refiner, locations.isubd, options);
    out.table = LimitTablePtr(std::move(r.table));
    out.deepestLevel = r.deepestLevel;
    out.numInterpolated = r.numInterpolated;
    return out;
}

// Time per location, in ns, from the benchmark's (real) time.
benchmark::Counter NsPerLocation(int numLocations) {
    return benchmark::Counter(numLocations * 1e-9, benchmark::Counter::kIsIterationInvariantRate |
                                                       benchmark::Counter::kInvert);
}

void BM_LocationBuild(benchmark::State& state, const std::string& side, const std::string& mesh) {
    GetLocations(mesh); // made outside the timing
    LocationTable table;
    for (auto _ : state) {
        state.PauseTiming();
        table = LocationTable();
        malloc_trim(0);
        state.ResumeTiming();
        table = BuildLocations(side, mesh);
        benchmark::DoNotOptimize(table.table.get());
    }
    if (table.table->GetNumStencils() != kNumLocations) {
        state.SkipWithError("not one stencil per location");
        return;
    }
    SetCounters(state, *table.table, 3);
    state.counters["ns_per_location"] = NsPerLocation(kNumLocations);
    if (table.deepestLevel >= 0) {
        state.counters["deepest_level"] = table.deepestLevel;
        state.counters["interpolated"] = table.numInterpolated;
    }
}

void BM_LocationEval(benchmark::State& state, const std::string& side, const std::string& mesh,
                     const std::string& evaluator) {
    const BenchMesh& b = GetMesh(mesh);
    const LimitTablePtr table = Cached<LimitTablePtr>(
        "location/" + side + "/" + mesh, [&] { return BuildLocations(side, mesh).table; });
    RunLimitEvaluation(state, b, *table, evaluator == "osdcpu", 0);
    state.counters["ns_per_location"] = NsPerLocation(table->GetNumStencils());
}

} // namespace

namespace isubd_bench {

void RegisterFVarLimitBenchmarks() {
    const std::pair<const char*, std::vector<int>> meshes[] = {{"valences1k", {3, 4}},
                                                               {"grid316", {1}}};
    // No MinTime(): the default (0.5 s), so that --benchmark_min_time shortens the smoke test.
    for (const auto& [mesh, levels] : meshes) {
        for (int level : levels) {
            const std::string m = mesh, tail = "/" + m + "/" + std::to_string(level);
            for (const char* side : {"isubd", "osd"}) {
                const std::string s = side;
                benchmark::RegisterBenchmark(("BM_FVarBuild/" + s + tail).c_str(), BM_FVarBuild, s,
                                             m, level)
                    ->Unit(benchmark::kMillisecond);
            }
            for (const char* side : {"isubd", "isubdloc", "osd"}) {
                const std::string s = side;
                benchmark::RegisterBenchmark(("BM_LimitBuild/" + s + tail).c_str(), BM_LimitBuild,
                                             s, m, level)
                    ->Unit(benchmark::kMillisecond);
            }
            for (const char* pair : {"isubd-osdcpu", "isubd-isubd", "osd-osdcpu", "osd-isubd"}) {
                const std::string e = pair;
                benchmark::RegisterBenchmark(("BM_FVarEval/" + e + tail).c_str(), BM_FVarEval, e, m,
                                             level)
                    ->Unit(benchmark::kMillisecond);
                benchmark::RegisterBenchmark(("BM_LimitEval/" + e + tail).c_str(), BM_LimitEval, e,
                                             m, level)
                    ->Unit(benchmark::kMillisecond);
            }
            for (const char* pair : {"isubdloc-osdcpu", "isubdloc-isubd"}) {
                const std::string e = pair;
                benchmark::RegisterBenchmark(("BM_LimitEval/" + e + tail).c_str(), BM_LimitEval, e,
                                             m, level)
                    ->Unit(benchmark::kMillisecond);
            }
        }
    }
    // Real time: isubd's location build and evaluator use OpenMP's threads.
    for (const char* mesh : {"valences1k", "grid316"}) {
        const std::string m = mesh;
        for (const char* side : {"isubd", "osd"}) {
            const std::string s = side;
            benchmark::RegisterBenchmark(("BM_LocationBuild/" + s + "/" + m).c_str(),
                                         BM_LocationBuild, s, m)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime();
            for (const char* evaluator : {"osdcpu", "isubd"}) {
                const std::string e = evaluator;
                benchmark::RegisterBenchmark(("BM_LocationEval/" + s + "/" + m + "/" + e).c_str(),
                                             BM_LocationEval, s, m, e)
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime();
            }
        }
    }
}

} // namespace isubd_bench
