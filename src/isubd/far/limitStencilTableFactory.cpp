#include "isubd/far/limitStencilTableFactory.h"

#include "isubd/far/refinerAccess.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/stencils/limitTangents.h"
#include "isubd/stencils/scheme.h"
#include "isubd/topology/parallel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace isubd {
namespace far {

namespace {

// A vertex's tangent masks scaled to the control mesh's parameter.
class ScaledTangents {
public:
    explicit ScaledTangents(const Refiner& refiner)
        : _level(internal::RefinerAccess::GetLevel(refiner, refiner.GetMaxLevel()))
        , _scheme(refiner.GetScheme())
        , _scale{std::pow(double(_scheme.GetArity(0)), refiner.GetMaxLevel()),
                 std::pow(double(_scheme.GetArity(1)), refiner.GetMaxLevel())} {}

    stencils::LimitTangents operator()(int vertex) const {
        stencils::LimitTangents t = _scheme.GetLimitTangents(_level, vertex);
        for (auto& term : t.du) {
            term.second *= _scale[t.duClass];
        }
        for (auto& term : t.dv) {
            term.second *= _scale[t.dvClass];
        }
        return t;
    }

private:
    const topology::QuadTopology& _level;
    const stencils::Scheme& _scheme;
    const double _scale[2];
};

// The rows of one thread's contiguous block of stencils.
template <class REAL>
struct Block {
    std::vector<int> sizes, sources;
    std::vector<REAL> w, du, dv;
};

// The limit stencils of `rows`: the position row and the masks' rows of the vertex table
// (over the control vertices), merged. Each thread gathers the masks of one contiguous
// block of rows and composes them into arrays of its own (no allocation per stencil, no
// masks kept for all rows); the blocks are then copied into place in parallel.
template <class REAL, class VERTEX_REAL>
std::unique_ptr<LimitStencilTableReal<REAL>>
Compose(const Refiner& refiner, const StencilTableReal<VERTEX_REAL>& vertexTable,
        const std::vector<int>& rows, int* numExact) {
    const ScaledTangents tangents(refiner);
    const int n = static_cast<int>(rows.size());
    const int numControl = vertexTable.GetNumControlVertices();
    std::vector<Block<REAL>> blocks;
    std::vector<int> sizes, offsets, sources;
    std::vector<REAL> w, du, dv;
    std::vector<std::size_t> blockStart;
    int exact = 0;
#pragma omp parallel reduction(+ : exact) if (n >= topology::kMinParallelItems)
    {
#ifdef _OPENMP
        const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
#else
        const int thread = 0, threads = 1;
#endif
#pragma omp single
        blocks.resize(std::size_t(threads));
        Block<REAL>& block = blocks[std::size_t(thread)];
        // Dense accumulators over the control vertices, cleared through `touched`.
        std::vector<double> acc(std::size_t(numControl) * 3, 0.0);
        std::vector<char> seen(std::size_t(numControl), 0);
        std::vector<int> touched;
        double* const accumulators = acc.data();
        char* const marks = seen.data();
        const int* const tableOffsets = vertexTable.GetOffsets().data();
        const int* const tableSizes = vertexTable.GetSizes().data();
        const int* const tableIndices = vertexTable.GetControlIndices().data();
        const VERTEX_REAL* const tableWeights = vertexTable.GetWeights().data();
        // Marks the sources first, then sums: the sums' order is the same, and the summing
        // loop keeps its pointers in registers (push_back may alias them).
        auto add = [&](int vertex, int which, double weight) {
            const int* indices = tableIndices + tableOffsets[vertex];
            const VERTEX_REAL* weights = tableWeights + tableOffsets[vertex];
            const int size = tableSizes[vertex];
            for (int k = 0; k < size; ++k) {
                const int c = indices[k];
                if (!marks[c]) {
                    marks[c] = 1;
                    touched.push_back(c);
                }
            }
            double* slot = accumulators + which;
            for (int k = 0; k < size; ++k) {
                slot[std::size_t(indices[k]) * 3] += weight * double(weights[k]);
            }
        };
        const int first = static_cast<int>(std::int64_t(n) * thread / threads);
        const int last = static_cast<int>(std::int64_t(n) * (thread + 1) / threads);
        // Reserved from the rows' own sizes (a limit stencil has about 1.3 times its vertex
        // stencil's entries), so that the arrays are not regrown and copied.
        std::size_t estimate = 0;
        for (int i = first; i < last; ++i) {
            estimate += std::size_t(vertexTable.GetSizes()[rows[std::size_t(i)]]) * 3 / 2 + 8;
        }
        block.sizes.reserve(std::size_t(last - first));
        for (auto* v : {&block.w, &block.du, &block.dv}) {
            v->reserve(estimate);
        }
        block.sources.reserve(estimate);
        for (int i = first; i < last; ++i) {
            const stencils::LimitTangents t = tangents(rows[std::size_t(i)]);
            exact += t.exact ? 1 : 0;
            touched.clear();
            add(rows[std::size_t(i)], 0, 1.0);
            for (const auto& term : t.du) {
                add(term.first, 1, term.second);
            }
            for (const auto& term : t.dv) {
                add(term.first, 2, term.second);
            }
            std::sort(touched.begin(), touched.end());
            block.sizes.push_back(static_cast<int>(touched.size()));
            for (int c : touched) {
                double* a = &acc[std::size_t(c) * 3];
                block.sources.push_back(c);
                block.w.push_back(REAL(a[0]));
                block.du.push_back(REAL(a[1]));
                block.dv.push_back(REAL(a[2]));
                a[0] = a[1] = a[2] = 0;
                seen[std::size_t(c)] = 0;
            }
        }
#pragma omp barrier
#pragma omp single
        {
            blockStart.push_back(0);
            for (const Block<REAL>& b : blocks) {
                blockStart.push_back(blockStart.back() + b.sources.size());
                sizes.insert(sizes.end(), b.sizes.begin(), b.sizes.end());
            }
            offsets.resize(sizes.size());
            int running = 0;
            for (std::size_t i = 0; i < sizes.size(); ++i) {
                offsets[i] = running;
                running += sizes[i];
            }
            sources.resize(blockStart.back());
            for (auto* v : {&w, &du, &dv}) {
                v->resize(blockStart.back());
            }
        }
        const std::size_t at = blockStart[std::size_t(thread)];
        std::copy(block.sources.begin(), block.sources.end(), sources.begin() + at);
        std::copy(block.w.begin(), block.w.end(), w.begin() + at);
        std::copy(block.du.begin(), block.du.end(), du.begin() + at);
        std::copy(block.dv.begin(), block.dv.end(), dv.begin() + at);
        block = Block<REAL>();
    }
    *numExact = exact;
    return std::make_unique<LimitStencilTableReal<REAL>>(numControl, std::move(sizes),
                                                         std::move(offsets), std::move(sources),
                                                         std::move(w), std::move(du),
                                                         std::move(dv));
}

// The float table of a double one: its weights rounded, as composing into float would.
std::unique_ptr<LimitStencilTable> ToFloat(const LimitStencilTableDouble& table) {
    auto round = [](const std::vector<double>& from) {
        return std::vector<float>(from.begin(), from.end());
    };
    return std::make_unique<LimitStencilTable>(
        table.GetNumControlVertices(), table.GetSizes(), table.GetOffsets(),
        table.GetControlIndices(), round(table.GetWeights()), round(table.GetDuWeights()),
        round(table.GetDvWeights()));
}

} // namespace

LimitStencilTableFactory::Result LimitStencilTableFactory::Create(Refiner& refiner,
                                                                  const Options& options) {
    if (options.maxLevel < refiner.GetFirstRefinedLevel()) {
        throw std::invalid_argument("limit stencils need at least one level of refinement");
    }
    StencilTableFactory::Options vertexOptions;
    vertexOptions.maxLevel = options.maxLevel;
    vertexOptions.generateIntermediateLevels = false;
    // Composed in double either way; the float vertex table (the factory's fast path) is
    // enough for a float limit table.
    vertexOptions.generateDoubleTable = options.generateDoubleTable;
    vertexOptions.memoryLimit = options.memoryLimit;
    StencilTableFactory::CheckMemory(refiner, vertexOptions);
    refiner.RefineUniform(options.maxLevel, true);
    const StencilTableFactory::Result vertexTables =
        StencilTableFactory::Create(refiner, vertexOptions);

    Result result;
    const topology::QuadTopology& level =
        internal::RefinerAccess::GetLevel(refiner, options.maxLevel);
    result.vertices = level.GetEmittedMesh().vertices;
    if (result.vertices.empty()) {
        result.vertices.resize(std::size_t(level.GetNumVertices()));
        for (int v = 0; v < level.GetNumVertices(); ++v) {
            result.vertices[std::size_t(v)] = v;
        }
    }
    if (options.generateDoubleTable) {
        result.tableDouble =
            Compose<double>(refiner, *vertexTables.tableDouble, result.vertices, &result.numExact);
        result.table = ToFloat(*result.tableDouble);
    } else {
        result.table =
            Compose<float>(refiner, *vertexTables.table, result.vertices, &result.numExact);
    }
    return result;
}

void EvaluateLimitTangents(const Refiner& refiner, const std::vector<stencils::Point3d>& points,
                           const std::vector<int>& rows, std::vector<stencils::Point3d>& du,
                           std::vector<stencils::Point3d>& dv) {
    const ScaledTangents tangents(refiner);
    const topology::QuadTopology& level =
        internal::RefinerAccess::GetLevel(refiner, refiner.GetMaxLevel());
    const int n = rows.empty() ? level.GetNumVertices() : static_cast<int>(rows.size());
    du.assign(std::size_t(n), stencils::Point3d{});
    dv.assign(std::size_t(n), stencils::Point3d{});
#pragma omp parallel for schedule(dynamic, 256) if (n >= topology::kMinParallelItems)
    for (int i = 0; i < n; ++i) {
        const stencils::LimitTangents t = tangents(rows.empty() ? i : rows[std::size_t(i)]);
        for (const auto& term : t.du) {
            for (int d = 0; d < 3; ++d) {
                du[std::size_t(i)][d] += term.second * points[std::size_t(term.first)][d];
            }
        }
        for (const auto& term : t.dv) {
            for (int d = 0; d < 3; ++d) {
                dv[std::size_t(i)][d] += term.second * points[std::size_t(term.first)][d];
            }
        }
    }
}

std::vector<stencils::Point3d> GetNormals(const std::vector<stencils::Point3d>& du,
                                          const std::vector<stencils::Point3d>& dv) {
    std::vector<stencils::Point3d> normals(du.size());
    for (std::size_t i = 0; i < du.size(); ++i) {
        const stencils::Point3d& a = du[i];
        const stencils::Point3d& b = dv[i];
        stencils::Point3d n{
            {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
        const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (length > 0 && std::isfinite(length)) {
            for (int d = 0; d < 3; ++d) {
                n[d] /= length;
            }
        } else {
            n = stencils::Point3d{};
        }
        normals[i] = n;
    }
    return normals;
}

} // namespace far
} // namespace isubd
