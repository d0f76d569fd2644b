#include "isubd/far/stencilTableFactory.h"

#include "isubd/far/levelCounts.h"

#include "isubd/stencils/refineLevel.h"
#include "isubd/stencils/sparseStencil.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace isubd {
namespace far {

namespace {

using internal::CountChild;
using internal::CountLevel0;
using internal::Counts;
using internal::TopologyBytes;
using topology::CompressedRows;

using Stencil = stencils::SparseStencil<double>;

// Sizes a large array that is about to be written in full. On Linux, asks for transparent
// huge pages first: page faults are most of the cost of first touching hundreds of
// megabytes (measured: a third of a level-4 build), and huge pages make them 512 times
// fewer. Elsewhere, and when the kernel says no, it is a plain resize.
template <class T>
void ReserveLarge(std::vector<T>& v, std::size_t n) {
    v.reserve(n);
#ifdef __linux__
    const std::size_t bytes = v.capacity() * sizeof(T);
    const std::uintptr_t huge = std::uintptr_t(2) << 20;
    if (bytes >= 4 * huge) {
        const std::uintptr_t begin =
            (reinterpret_cast<std::uintptr_t>(v.data()) + huge - 1) & ~(huge - 1);
        const std::uintptr_t end =
            (reinterpret_cast<std::uintptr_t>(v.data()) + bytes) & ~(huge - 1);
        if (end > begin) {
            // An address rounded to a page boundary: the integer round trip is the point.
            // NOLINTNEXTLINE(performance-no-int-to-ptr)
            madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
        }
    }
#endif
}

template <class T>
void ResizeLarge(std::vector<T>& v, std::size_t n) {
    v.clear();
    ReserveLarge(v, n);
    v.resize(n);
}

// The level's own stencils, over the previous level's vertices: the scheme's rules run on
// identity stencils (the point facade).
CompressedRows LevelRows(const Refiner& refiner, int level) {
    const int numParents = refiner.GetLevel(level - 1).GetNumVertices();
    std::vector<Stencil> parents(numParents), children(refiner.GetLevel(level).GetNumVertices());
    for (int i = 0; i < numParents; ++i) {
        parents[i] = Stencil::Control(i);
    }
    stencils::RefineLevel(refiner.GetScheme(), refiner.GetRefinement(level), parents.data(),
                          children.data());
    parents = std::vector<Stencil>();
    CompressedRows rows;
    const int numChildren = static_cast<int>(children.size());
    rows.offsets.assign(numChildren + 1, 0);
#pragma omp parallel for schedule(static)
    for (int c = 0; c < numChildren; ++c) {
        children[c].Finalize();
        rows.offsets[c + 1] = static_cast<int>(children[c].GetEntries().size());
    }
    for (int c = 0; c < numChildren; ++c) {
        rows.offsets[c + 1] += rows.offsets[c];
    }
#pragma omp parallel sections
    {
#pragma omp section
        ResizeLarge(rows.indices, rows.offsets.back());
#pragma omp section
        ResizeLarge(rows.weights, rows.offsets.back());
    }
#pragma omp parallel for schedule(static)
    for (int c = 0; c < numChildren; ++c) {
        int k = rows.offsets[c];
        for (const auto& e : children[c].GetEntries()) {
            rows.indices[k] = e.first;
            rows.weights[k++] = e.second;
        }
        children[c] = Stencil(); // release as we go
    }
    return rows;
}

// level * previous: the stencils of `level` over whatever `previous` is over (the control
// vertices), with weights of type REAL. Rows are merged through a dense accumulator indexed
// by control vertex, one per thread. A first pass sizes the rows, so that the second
// writes them in place: this touches the (large) output once, which costs less than
// growing or copying it, since first touches of fresh memory dominate here. The result
// does not depend on the number of threads.
template <class REAL>
void Compose(const CompressedRows& level, const CompressedRows& previous, int numControl,
             std::vector<int>& offsets, std::vector<int>& indices, std::vector<REAL>& weights) {
    const int numRows = level.GetNumRows();
    offsets.assign(numRows + 1, 0);
#pragma omp parallel
    {
        std::vector<double> accumulator(numControl, 0.0);
        std::vector<int> stamp(numControl, -1), touched;
        auto gather = [&](int r) {
            touched.clear();
            for (int k = level.offsets[r]; k < level.offsets[r + 1]; ++k) {
                const int p = level.indices[k];
                const double w = level.weights[k];
                for (int j = previous.offsets[p]; j < previous.offsets[p + 1]; ++j) {
                    const int c = previous.indices[j];
                    if (stamp[c] != r) {
                        stamp[c] = r;
                        accumulator[c] = w * previous.weights[j];
                        touched.push_back(c);
                    } else {
                        accumulator[c] += w * previous.weights[j];
                    }
                }
            }
        };
#pragma omp for schedule(static)
        for (int r = 0; r < numRows; ++r) {
            gather(r);
            int size = 0;
            for (int c : touched) {
                size += accumulator[c] != 0.0;
            }
            offsets[r + 1] = size;
        }
#pragma omp single
        for (int r = 0; r < numRows; ++r) {
            offsets[r + 1] += offsets[r];
        }
        // First touches of the output cost most (page faults): one array per thread.
#pragma omp sections
        {
#pragma omp section
            ResizeLarge(indices, offsets.back());
#pragma omp section
            ResizeLarge(weights, offsets.back());
        }
        std::fill(stamp.begin(), stamp.end(), -1);
#pragma omp for schedule(static)
        for (int r = 0; r < numRows; ++r) {
            gather(r);
            int k = offsets[r];
            for (int c : touched) {
                if (accumulator[c] != 0.0) {
                    indices[k] = c;
                    weights[k++] = static_cast<REAL>(accumulator[c]);
                }
            }
        }
    }
}

CompressedRows Compose(const CompressedRows& level, const CompressedRows& previous,
                       int numControl) {
    CompressedRows out;
    Compose(level, previous, numControl, out.offsets, out.indices, out.weights);
    return out;
}

// Drops weights below the tolerance, adding their sum to the row's largest weight.
void DropBelow(CompressedRows& rows, double tolerance) {
    std::size_t out = 0;
    int begin = 0;
    for (int r = 0; r < rows.GetNumRows(); ++r) {
        const int end = rows.offsets[r + 1];
        int largest = begin;
        for (int k = begin; k < end; ++k) {
            if (std::abs(rows.weights[k]) > std::abs(rows.weights[largest])) {
                largest = k;
            }
        }
        double dropped = 0;
        std::size_t kept = out;
        for (int k = begin; k < end; ++k) {
            if (k != largest && std::abs(rows.weights[k]) < tolerance) {
                dropped += rows.weights[k];
                continue;
            }
            if (k == largest) {
                kept = out;
            }
            rows.indices[out] = rows.indices[k];
            rows.weights[out] = rows.weights[k];
            ++out;
        }
        if (end > begin) {
            rows.weights[kept] += dropped;
        }
        begin = end;
        rows.offsets[r + 1] = static_cast<int>(out);
    }
    rows.indices.resize(out);
    rows.weights.resize(out);
}

// The table being assembled: Far's arrays, weights in double.
struct TableData {
    std::vector<int> sizes, offsets, sources;
    std::vector<double> weights;

    void Append(CompressedRows&& rows, int sourceBase) {
        const int numRows = rows.GetNumRows();
        if (sources.empty() && sourceBase == 0) {
            // The usual case, the last level alone: move the arrays instead of copying.
            sizes.resize(numRows);
            for (int r = 0; r < numRows; ++r) {
                sizes[r] = rows.offsets[r + 1] - rows.offsets[r];
            }
            rows.offsets.pop_back();
            offsets = std::move(rows.offsets);
            sources = std::move(rows.indices);
            weights = std::move(rows.weights);
            return;
        }
        const int base = static_cast<int>(sources.size());
        for (int r = 0; r < numRows; ++r) {
            offsets.push_back(base + rows.offsets[r]);
            sizes.push_back(rows.offsets[r + 1] - rows.offsets[r]);
        }
        for (int i : rows.indices) {
            sources.push_back(i + sourceBase);
        }
        weights.insert(weights.end(), rows.weights.begin(), rows.weights.end());
        rows = CompressedRows();
    }

    void AppendIdentity(int count) { Append(topology::IdentityRows(count), 0); }
};

// Whether Create() composes the last level straight into the float table.
bool IsDirect(const StencilTableFactory::Options& o) {
    return !o.generateIntermediateLevels && !o.generateDoubleTable && !o.generateControlVerts &&
           o.weightTolerance <= 0 && o.maxLevel >= 2;
}

// --- EstimateMemory -----------------------------------------------------------------------

// Bytes per stored entry: an index and a double weight in rows; index and float in the
// float table; a sparse stencil entry while a level's own rules run (with the slack of its
// vector), and per sparse stencil its vector and heap block.
constexpr double kRowBytes = sizeof(int) + sizeof(double);
constexpr double kFloatBytes = sizeof(int) + sizeof(float);
constexpr double kStencilBytes = 1.25 * sizeof(std::pair<int, double>);
constexpr double kPerStencil = sizeof(std::vector<std::pair<int, double>>) + 16;

// What the levels of a build need: their topology, the peak of composing them, and the
// entries and stencils they leave in the table.
struct LevelsEstimate {
    double topologyBytes, tableEntries, stencils, peak;
};

// Level by level: the child topology, running the rules, and composing.
LevelsEstimate EstimateLevels(const stencils::Scheme& scheme, const topology::QuadTopology& level0,
                              const StencilTableFactory::Options& o) {
    const double n = scheme.GetArity(0), m = scheme.GetArity(1);
    Counts c = CountLevel0(level0);
    const bool cascade = o.generateIntermediateLevels && !o.factorizeIntermediateLevels;
    // A level's own stencils (over the level before it) have the shape of level 1's
    // factorized stencils.
    const double levelSize = scheme.GetFactorizedStencilSize(1);
    // Topology: level 0's, which the refiner holds throughout, and every child level's.
    LevelsEstimate estimate{TopologyBytes(c), 0, 0, 0};
    double previous = 0;
    for (int level = 1; level <= o.maxLevel; ++level) {
        const Counts next = CountChild(c, n, m);
        estimate.topologyBytes += TopologyBytes(next);
        const double own = next.vertices * levelSize;
        const double entries =
            cascade || level == 1 ? own : next.vertices * scheme.GetFactorizedStencilSize(level);
        // Held through the level: the table's earlier levels and the previous level's rows.
        const double held = estimate.tableEntries * kRowBytes + previous * kRowBytes;
        // Running the rules: parent identity stencils, child sparse stencils, then their
        // rows, all at once.
        const double rules = c.vertices * (kPerStencil + kStencilBytes) +
                             next.vertices * kPerStencil + own * (kStencilBytes + kRowBytes);
        // Composing: this level's own rows and its rows over the control vertices (straight
        // in float for the last level of a direct build).
        const double outBytes = (IsDirect(o) && level == o.maxLevel) ? kFloatBytes : kRowBytes;
        const double compose = level == 1 && !cascade ? 0 : own * kRowBytes + entries * outBytes;
        estimate.peak = std::max(estimate.peak, held + std::max(rules, compose));
        if (level == o.maxLevel || o.generateIntermediateLevels) {
            estimate.tableEntries += entries;
            estimate.stencils += next.vertices;
        }
        previous = entries;
        c = next;
    }
    return estimate;
}

// At the end: the assembled rows (kept as the double table, if asked) and the float table;
// a direct build holds only the float table.
double EstimateTables(const LevelsEstimate& levels, const topology::QuadTopology& level0,
                      const StencilTableFactory::Options& o) {
    double tableEntries = levels.tableEntries, stencils = levels.stencils;
    if (o.generateControlVerts) {
        tableEntries += level0.GetNumVertices();
        stencils += level0.GetNumVertices();
    }
    // The double table copies the indices, sizes and offsets.
    return tableEntries * (IsDirect(o) ? kFloatBytes : kRowBytes + kFloatBytes) +
           stencils * 4 * sizeof(int) +
           (o.generateDoubleTable ? (tableEntries + 2 * stencils) * sizeof(int) : 0);
}

// --- Create -------------------------------------------------------------------------------

// A table being built, level by level.
struct Build {
    Build(const Refiner& r, const StencilTableFactory::Options& options)
        : refiner(r)
        , o(options)
        , numControl(r.GetNumControlVertices())
        , cascade(o.generateIntermediateLevels && !o.factorizeIntermediateLevels) {
        layout.numControlVertices = numControl;
        layout.controlVertexStencils = o.generateControlVerts;
        layout.factorized = !cascade;
        layout.firstLevel = o.generateIntermediateLevels ? 1 : o.maxLevel;
        layout.lastLevel = o.maxLevel;
    }

    const Refiner& refiner;
    const StencilTableFactory::Options& o; // maxLevel within the refiner's levels
    const int numControl;
    const bool cascade;
    StencilLayout layout;
    TableData data;
    CompressedRows factorized; // the previous level over the control vertices
    bool haveFactorized = false;
    int levelBase = 0; // the previous level's first vertex in a cascading table's buffer
};

// The level's own rows, after reporting progress.
CompressedRows NextLevelRows(const Build& b, int level) {
    if (b.o.progress) {
        b.o.progress(level, b.o.maxLevel);
    }
    return LevelRows(b.refiner, level);
}

// Level 0 when it is not the control mesh (non-quad input, split): a level of its own, in
// the table when cascading, else what level 1 composes with.
void AddControlMap(Build& b) {
    const ControlMap& map = b.refiner.GetControlMap();
    if (map.IsIdentity()) {
        return;
    }
    CompressedRows level0 = map.rows;
    if (b.cascade) {
        b.layout.firstLevel = 0;
        b.layout.levelBegin.push_back(static_cast<int>(b.data.sizes.size()));
        b.data.Append(std::move(level0), 0);
        b.levelBase = b.numControl;
    } else {
        b.factorized = std::move(level0);
        b.haveFactorized = true;
    }
}

// Levels 1 .. lastLevel, each over the control vertices (over the level before it when
// cascading); the table's levels are appended to b.data, the last one (options.maxLevel)
// handed over whole. b.factorized is left holding the last level composed, unless that is
// options.maxLevel.
void ComposeLevels(Build& b, int lastLevel) {
    for (int level = 1; level <= lastLevel; ++level) {
        CompressedRows rows = NextLevelRows(b, level);
        if (!b.cascade && b.haveFactorized) {
            rows = Compose(rows, b.factorized, b.numControl);
        }
        if (level == b.o.maxLevel || b.o.generateIntermediateLevels) {
            b.layout.levelBegin.push_back(static_cast<int>(b.data.sizes.size()));
            const int base = b.cascade ? b.levelBase : 0;
            if (level == b.o.maxLevel) {
                // Not composed further: drop in place and hand the arrays over.
                if (b.o.weightTolerance > 0) {
                    DropBelow(rows, b.o.weightTolerance);
                }
                b.data.Append(std::move(rows), base);
                return; // the last level: nothing composes from its rows
            } else if (b.o.weightTolerance > 0) {
                // Later levels compose from the full weights.
                CompressedRows dropped = rows;
                DropBelow(dropped, b.o.weightTolerance);
                b.data.Append(std::move(dropped), base);
            } else {
                b.data.Append(CompressedRows(rows), base);
            }
        }
        b.levelBase += b.refiner.GetLevel(level - 1).GetNumVertices();
        b.factorized = std::move(rows);
        b.haveFactorized = true;
    }
}

// The direct build's last level (after ComposeLevels up to the level before it): composed
// straight into the float table's arrays, with float weights (half the memory touched).
StencilTableFactory::Result CreateDirect(Build& b) {
    CompressedRows rows = NextLevelRows(b, b.o.maxLevel);
    std::vector<int> offsets, sources, sizes(rows.GetNumRows());
    std::vector<float> weights;
    Compose(rows, b.factorized, b.numControl, offsets, sources, weights);
    rows = CompressedRows();
    b.factorized = CompressedRows();
    for (std::size_t r = 0; r < sizes.size(); ++r) {
        sizes[r] = offsets[r + 1] - offsets[r];
    }
    offsets.pop_back();
    b.layout.levelBegin = {0, static_cast<int>(sizes.size())};
    StencilTableFactory::Result result;
    result.table =
        std::make_unique<StencilTable>(b.numControl, std::move(sizes), std::move(offsets),
                                       std::move(sources), std::move(weights), std::move(b.layout));
    return result;
}

// The float table from the assembled rows (after ComposeLevels), and the double table if
// asked.
StencilTableFactory::Result CreateTables(Build& b) {
    b.layout.levelBegin.push_back(static_cast<int>(b.data.sizes.size()));
    b.factorized = CompressedRows();
    TableData& data = b.data;
    StencilTableFactory::Result result;
    std::vector<float> weightsFloat;
    ResizeLarge(weightsFloat, data.weights.size());
    std::copy(data.weights.begin(), data.weights.end(), weightsFloat.begin());
    if (b.o.generateDoubleTable) {
        result.tableDouble =
            std::make_unique<StencilTableDouble>(b.numControl, data.sizes, data.offsets,
                                                 data.sources, std::move(data.weights), b.layout);
    } else {
        data.weights = std::vector<double>();
    }
    result.table = std::make_unique<StencilTable>(b.numControl, std::move(data.sizes),
                                                  std::move(data.offsets), std::move(data.sources),
                                                  std::move(weightsFloat), std::move(b.layout));
    return result;
}

} // namespace

std::string FormatBytes(std::uint64_t bytes) {
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
    double value = static_cast<double>(bytes);
    int unit = 0;
    while (value >= 1024 && unit < 5) {
        value /= 1024;
        ++unit;
    }
    char text[32];
    std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", value, units[unit]);
    return text;
}

std::uint64_t StencilTableFactory::EstimateMemory(const stencils::Scheme& scheme,
                                                  const topology::QuadTopology& level0,
                                                  const Options& o) {
    const LevelsEstimate levels = EstimateLevels(scheme, level0, o);
    const double tables = EstimateTables(levels, level0, o);
    // Saturates: deep levels overflow every count (a double reaches infinity, and a cast of
    // a double past 2^64 to an integer is undefined).
    return internal::SaturateBytes(levels.topologyBytes + std::max(levels.peak, tables));
}

void StencilTableFactory::CheckMemory(const stencils::Scheme& scheme,
                                      const topology::QuadTopology& level0, const Options& o) {
    internal::CheckLevelLimit(scheme, o.maxLevel);
    internal::CheckEstimate(scheme, level0, o.maxLevel, EstimateMemory(scheme, level0, o),
                            o.memoryLimit);
}

StencilTableFactory::Result StencilTableFactory::Create(const Refiner& refiner,
                                                        const Options& options) {
    // As Far's factory: the levels the refiner holds, up to options.maxLevel.
    Options o = options;
    o.maxLevel = std::min(options.maxLevel, refiner.GetMaxLevel());
    if (o.maxLevel < refiner.GetFirstRefinedLevel()) {
        throw std::invalid_argument("the refiner holds no refined level (refine it first)");
    }
    CheckMemory(refiner.GetScheme(), refiner.GetLevel(0), o);

    Build b(refiner, o);
    if (o.generateControlVerts) {
        b.data.AppendIdentity(b.numControl);
    }
    AddControlMap(b);
    if (o.maxLevel == 0) {
        if (!b.cascade) {
            b.layout.levelBegin.push_back(static_cast<int>(b.data.sizes.size()));
            b.data.Append(std::move(b.factorized), 0);
        }
        return CreateTables(b);
    }
    // The common request, the last level alone in float: the levels before it as usual,
    // then the last one straight into the table.
    if (IsDirect(o)) {
        ComposeLevels(b, o.maxLevel - 1);
        return CreateDirect(b);
    }
    ComposeLevels(b, o.maxLevel);
    return CreateTables(b);
}

} // namespace far
} // namespace isubd
