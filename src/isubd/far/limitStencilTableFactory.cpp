#include "isubd/far/limitStencilTableFactory.h"

#include "isubd/far/refinerAccess.h"
#include "isubd/far/stencilTableFactory.h"
#include "isubd/stencils/limitTangents.h"
#include "isubd/stencils/scheme.h"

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

// The masks of the emitted vertices, scaled to the control mesh's parameter.
struct Masks {
    std::vector<stencils::LimitTangents> tangents;
    int numExact = 0;
};

Masks GatherMasks(const Refiner& refiner, const std::vector<int>& rows) {
    const int L = refiner.GetMaxLevel();
    const topology::QuadTopology& level = internal::RefinerAccess::GetLevel(refiner, L);
    const stencils::Scheme& scheme = refiner.GetScheme();
    const double scale[2] = {std::pow(double(scheme.GetArity(0)), L),
                             std::pow(double(scheme.GetArity(1)), L)};
    const int n = rows.empty() ? level.GetNumVertices() : static_cast<int>(rows.size());
    Masks masks;
    masks.tangents.resize(std::size_t(n));
    int exact = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : exact)
    for (int i = 0; i < n; ++i) {
        stencils::LimitTangents t = scheme.GetLimitTangents(level, rows.empty() ? i : rows[i]);
        for (auto& term : t.du) {
            term.second *= scale[t.duClass];
        }
        for (auto& term : t.dv) {
            term.second *= scale[t.dvClass];
        }
        exact += t.exact ? 1 : 0;
        masks.tangents[std::size_t(i)] = std::move(t);
    }
    masks.numExact = exact;
    return masks;
}

// The limit stencils of `rows`: the position row and the masks' rows of the vertex table
// (over the control vertices), merged. Each thread composes one contiguous block of rows
// into arrays of its own, appended in order at the end (no allocation per stencil).
template <class REAL, class VERTEX_REAL>
std::unique_ptr<LimitStencilTableReal<REAL>>
Compose(const StencilTableReal<VERTEX_REAL>& vertexTable, const std::vector<int>& rows,
        const Masks& masks) {
    const int n = static_cast<int>(rows.size());
    const int numControl = vertexTable.GetNumControlVertices();
    struct Block {
        std::vector<int> sizes, sources;
        std::vector<REAL> w, du, dv;
    };
    std::vector<Block> blocks;
#pragma omp parallel
    {
#ifdef _OPENMP
        const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
#else
        const int thread = 0, threads = 1;
#endif
#pragma omp single
        blocks.resize(std::size_t(threads));
        Block& block = blocks[std::size_t(thread)];
        // Dense accumulators over the control vertices, cleared through `touched`.
        std::vector<double> acc(std::size_t(numControl) * 3, 0.0);
        std::vector<char> seen(std::size_t(numControl), 0);
        std::vector<int> touched;
        auto add = [&](int vertex, int which, double weight) {
            const int begin = vertexTable.GetOffsets()[vertex];
            const int size = vertexTable.GetSizes()[vertex];
            const int* indices = &vertexTable.GetControlIndices()[begin];
            const VERTEX_REAL* weights = &vertexTable.GetWeights()[begin];
            for (int k = 0; k < size; ++k) {
                const int c = indices[k];
                if (!seen[std::size_t(c)]) {
                    seen[std::size_t(c)] = 1;
                    touched.push_back(c);
                }
                acc[std::size_t(c) * 3 + which] += weight * double(weights[k]);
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
        block.sources.reserve(estimate);
        block.w.reserve(estimate);
        block.du.reserve(estimate);
        block.dv.reserve(estimate);
        for (int i = first; i < last; ++i) {
            touched.clear();
            add(rows[std::size_t(i)], 0, 1.0);
            for (const auto& term : masks.tangents[std::size_t(i)].du) {
                add(term.first, 1, term.second);
            }
            for (const auto& term : masks.tangents[std::size_t(i)].dv) {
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
    }
    std::vector<int> sizes, offsets, sources;
    std::vector<REAL> w, du, dv;
    std::size_t total = 0;
    for (const Block& b : blocks) {
        total += b.sources.size();
    }
    sizes.reserve(std::size_t(n));
    offsets.reserve(std::size_t(n));
    for (auto* v : {&w, &du, &dv}) {
        v->reserve(total);
    }
    sources.reserve(total);
    for (Block& b : blocks) {
        sizes.insert(sizes.end(), b.sizes.begin(), b.sizes.end());
        sources.insert(sources.end(), b.sources.begin(), b.sources.end());
        w.insert(w.end(), b.w.begin(), b.w.end());
        du.insert(du.end(), b.du.begin(), b.du.end());
        dv.insert(dv.end(), b.dv.begin(), b.dv.end());
        b = Block();
    }
    int running = 0;
    for (int size : sizes) {
        offsets.push_back(running);
        running += size;
    }
    return std::make_unique<LimitStencilTableReal<REAL>>(numControl, sizes, offsets, sources, w, du,
                                                         dv);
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
    const Masks masks = GatherMasks(refiner, result.vertices);
    result.numExact = masks.numExact;
    if (options.generateDoubleTable) {
        result.tableDouble = Compose<double>(*vertexTables.tableDouble, result.vertices, masks);
        result.table = Compose<float>(*vertexTables.tableDouble, result.vertices, masks);
    } else {
        result.table = Compose<float>(*vertexTables.table, result.vertices, masks);
    }
    return result;
}

void EvaluateLimitTangents(const Refiner& refiner, const std::vector<stencils::Point3d>& points,
                           const std::vector<int>& rows, std::vector<stencils::Point3d>& du,
                           std::vector<stencils::Point3d>& dv) {
    const Masks masks = GatherMasks(refiner, rows);
    const int n = static_cast<int>(masks.tangents.size());
    du.assign(std::size_t(n), stencils::Point3d{});
    dv.assign(std::size_t(n), stencils::Point3d{});
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
        const stencils::LimitTangents& t = masks.tangents[std::size_t(i)];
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
