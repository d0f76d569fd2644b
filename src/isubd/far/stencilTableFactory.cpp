// StencilTableFactory::Create: each level's own stencils, composed level by level into the
// tables. (The memory estimate is stencilTableEstimate.cpp's.)

#include "isubd/far/stencilTableFactory.h"

#include "isubd/far/heapAdvice.h"
#include "isubd/far/levelCounts.h"
#include "isubd/far/levelRows.h"
#include "isubd/far/refinerAccess.h"

#include "isubd/stencils/refineLevel.h"
#include "isubd/stencils/scheme.h"
#include "isubd/stencils/sparseStencil.h"
#include "isubd/topology/parallel.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace isubd {
namespace far {

namespace internal {

using topology::CompressedRows;
using Stencil = stencils::SparseStencil<double>;

// The level's own stencils, over the previous level's vertices: the scheme's rules run on
// identity stencils (the point facade).
CompressedRows BuildLevelRows(const Refiner& refiner, int level) {
    const int numParents = refiner.GetLevel(level - 1).GetNumVertices();
    std::vector<Stencil> parents(numParents), children(refiner.GetLevel(level).GetNumVertices());
    for (int i = 0; i < numParents; ++i) {
        parents[i] = Stencil::Control(i);
    }
    stencils::RefineLevel(refiner.GetScheme(),
                          internal::RefinerAccess::GetRefinement(refiner, level), parents.data(),
                          children.data());
    parents = std::vector<Stencil>();
    CompressedRows rows;
    const int numChildren = static_cast<int>(children.size());
    rows.offsets.assign(numChildren + 1, 0);
#pragma omp parallel for schedule(static) if (numChildren >= topology::kMinParallelItems)
    for (int c = 0; c < numChildren; ++c) {
        children[c].Finalize();
        rows.offsets[c + 1] = static_cast<int>(children[c].GetEntries().size());
    }
    for (int c = 0; c < numChildren; ++c) {
        rows.offsets[c + 1] += rows.offsets[c];
    }
#pragma omp parallel sections if (numChildren >= topology::kMinParallelItems)
    {
#pragma omp section
        ResizeLarge(rows.indices, rows.offsets.back());
#pragma omp section
        ResizeLarge(rows.weights, rows.offsets.back());
    }
#pragma omp parallel for schedule(static) if (numChildren >= topology::kMinParallelItems)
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

} // namespace internal

namespace {

using internal::IsDirect;
using internal::ResizeLarge;
using topology::CompressedRows;

using Stencil = stencils::SparseStencil<double>;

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
#pragma omp parallel if (numRows >= topology::kMinParallelItems)
    {
        // Dense accumulators, zeroed after each row through `touched`. The loop has no
        // branch (a source's first touch is unpredictable) and keeps its pointers in
        // registers; the sums are the same, since 0 + x == x for every x != 0 and a zero
        // sum is dropped either way.
        std::vector<double> accumulatorBuffer(static_cast<std::size_t>(numControl), 0.0);
        std::vector<int> stampBuffer(static_cast<std::size_t>(numControl), -1);
        // One slot more than sources: every entry is written at the end before it counts.
        std::vector<int> touchedBuffer(static_cast<std::size_t>(numControl) + 1);
        double* const accumulator = accumulatorBuffer.data();
        int* const stamp = stampBuffer.data();
        int* const touched = touchedBuffer.data();
        int numTouched = 0;
        const int* const previousOffsets = previous.offsets.data();
        const int* const previousIndices = previous.indices.data();
        const double* const previousWeights = previous.weights.data();
        // The parents' rows are read at random from an array larger than the caches: the
        // next row's are asked for before this row is summed.
        auto prefetch = [&](int r) {
            for (int k = level.offsets[r]; k < level.offsets[r + 1]; ++k) {
                const int p = level.indices[k];
                const int begin = previousOffsets[p], end = previousOffsets[p + 1];
                for (int j = begin; j < end; j += 16) {
                    __builtin_prefetch(previousIndices + j);
                }
                for (int j = begin; j < end; j += 8) {
                    __builtin_prefetch(previousWeights + j);
                }
            }
        };
        auto gather = [&](int r) {
            if (r + 1 < numRows) {
                prefetch(r + 1);
            }
            int count = 0;
            for (int k = level.offsets[r]; k < level.offsets[r + 1]; ++k) {
                const int p = level.indices[k];
                const double w = level.weights[k];
                const int end = previousOffsets[p + 1];
                for (int j = previousOffsets[p]; j < end; ++j) {
                    const int c = previousIndices[j];
                    touched[count] = c;
                    count += stamp[c] != r;
                    stamp[c] = r;
                    accumulator[c] += w * previousWeights[j];
                }
            }
            numTouched = count;
        };
#pragma omp for schedule(static)
        for (int r = 0; r < numRows; ++r) {
            gather(r);
            int size = 0;
            for (int k = 0; k < numTouched; ++k) {
                size += accumulator[touched[k]] != 0.0;
                accumulator[touched[k]] = 0.0;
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
        std::fill(stampBuffer.begin(), stampBuffer.end(), -1);
#pragma omp for schedule(static)
        for (int r = 0; r < numRows; ++r) {
            gather(r);
            int k = offsets[r];
            for (int t = 0; t < numTouched; ++t) {
                const int c = touched[t];
                if (accumulator[c] != 0.0) {
                    indices[k] = c;
                    weights[k++] = static_cast<REAL>(accumulator[c]);
                }
                accumulator[c] = 0.0;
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
    return internal::BuildLevelRows(b.refiner, level);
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

StencilTableFactory::Result StencilTableFactory::Create(const Refiner& refiner,
                                                        const Options& options) {
    // As Far's factory: the levels the refiner holds, up to options.maxLevel.
    Options o = options;
    o.maxLevel = std::min(options.maxLevel, refiner.GetMaxLevel());
    if (o.maxLevel < refiner.GetFirstRefinedLevel()) {
        throw std::invalid_argument("the refiner holds no refined level (refine it first)");
    }
    CheckMemory(refiner, o);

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
