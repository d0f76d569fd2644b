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
#include <utility>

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

    const topology::QuadTopology& GetLevel() const { return _level; }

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

// Dense accumulators over the control vertices of one thread, cleared through the list of
// sources a row touched (a buffer rather than a vector, so that the loops keep their
// pointers in registers; one slot more than sources, since Add writes each entry there
// before it counts it).
template <class VERTEX_REAL>
class Accumulator {
public:
    explicit Accumulator(const StencilTableReal<VERTEX_REAL>& table)
        : _sums(std::size_t(table.GetNumControlVertices()) * 3, 0.0)
        , _marks(std::size_t(table.GetNumControlVertices()), 0)
        , _touched(std::size_t(table.GetNumControlVertices()) + 1)
        , _offsets(table.GetOffsets().data())
        , _sizes(table.GetSizes().data())
        , _indices(table.GetControlIndices().data())
        , _weights(table.GetWeights().data()) {}

    // Asks the memory system for a vertex's stencil, which Add reads later: rows are read
    // at random from a table larger than the caches, and waiting for each is most of
    // the composition's time.
    void Prefetch(int vertex) const {
        const int begin = _offsets[vertex], size = _sizes[vertex];
        const char* indices = reinterpret_cast<const char*>(_indices + begin);
        const char* weights = reinterpret_cast<const char*>(_weights + begin);
        for (int b = 0; b < size * int(sizeof(int)); b += 64) {
            __builtin_prefetch(indices + b);
        }
        for (int b = 0; b < size * int(sizeof(VERTEX_REAL)); b += 64) {
            __builtin_prefetch(weights + b);
        }
    }
    // Adds weight times the vertex's stencil to output `which` (0 position, 1 du, 2 dv).
    void Add(int vertex, int which, double weight) {
        const int* indices = _indices + _offsets[vertex];
        const VERTEX_REAL* weights = _weights + _offsets[vertex];
        const int size = _sizes[vertex];
        double* const slot = _sums.data() + which;
        char* const marks = _marks.data();
        int* const touched = _touched.data();
        int count = _numTouched;
        for (int k = 0; k < size; ++k) {
            const int c = indices[k];
            touched[count] = c;
            count += marks[c] ^ 1;
            marks[c] = 1;
            slot[std::size_t(c) * 3] += weight * double(weights[k]);
        }
        _numTouched = count;
    }
    // The sources touched since the last Clear, sorted.
    int Sort() {
        std::sort(_touched.data(), _touched.data() + _numTouched);
        return _numTouched;
    }
    // Writes the (sorted) sources and their three sums, rounded to REAL, and clears them.
    template <class REAL>
    void Emit(int* sources, REAL* w, REAL* du, REAL* dv) {
        for (int k = 0; k < _numTouched; ++k) {
            const int c = _touched[std::size_t(k)];
            double* sums = &_sums[std::size_t(c) * 3];
            sources[k] = c;
            w[k] = REAL(sums[0]);
            du[k] = REAL(sums[1]);
            dv[k] = REAL(sums[2]);
            sums[0] = sums[1] = sums[2] = 0;
            _marks[std::size_t(c)] = 0;
        }
        _numTouched = 0;
    }

private:
    std::vector<double> _sums;
    std::vector<char> _marks;
    std::vector<int> _touched;
    int _numTouched = 0;
    const int *_offsets, *_sizes, *_indices;
    const VERTEX_REAL* _weights;
};

// The stencils of a contiguous block of rows.
template <class REAL>
struct Rows {
    std::vector<int> sizes, sources;
    std::vector<REAL> w, du, dv;

    void Reserve(std::size_t rows, std::size_t entries) {
        sizes.reserve(rows);
        sources.reserve(entries);
        for (auto* v : {&w, &du, &dv}) {
            v->reserve(entries);
        }
    }
};

// Appends member `array` of each block to the table's, freeing it.
template <class T, class REAL>
void AppendBlocks(std::vector<T> Rows<REAL>::*array, Rows<REAL>& table,
                  std::vector<Rows<REAL>>& blocks) {
    for (Rows<REAL>& block : blocks) {
        (table.*array).insert((table.*array).end(), (block.*array).begin(), (block.*array).end());
        std::vector<T>().swap(block.*array);
    }
}

// The limit stencils of `rows`: the position row and the masks' rows of the vertex table
// (over the control vertices), merged. Each thread gathers the masks of one contiguous
// block of rows as it composes them, so that the vertex table's rows (read at random,
// the cost here besides fresh memory) are read once. The first thread writes into the
// table's arrays themselves, reserved for all rows (reserving touches no memory); the
// others' blocks are appended.
template <class REAL, class VERTEX_REAL>
std::unique_ptr<LimitStencilTableReal<REAL>>
Compose(const Refiner& refiner, const StencilTableReal<VERTEX_REAL>& vertexTable,
        const std::vector<int>& rows, int* numExact) {
    const ScaledTangents tangents(refiner);
    const int n = static_cast<int>(rows.size());
    // About 1.3 times a vertex stencil's entries in a limit stencil's.
    std::size_t estimate = 0;
    for (int v : rows) {
        estimate += std::size_t(vertexTable.GetSizes()[std::size_t(v)]) * 3 / 2 + 8;
    }
    Rows<REAL> table;
    table.Reserve(std::size_t(n), estimate);
    std::vector<Rows<REAL>> others;
    int exact = 0;
#pragma omp parallel reduction(+ : exact) if (n >= topology::kMinParallelItems)
    {
#ifdef _OPENMP
        const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
#else
        const int thread = 0, threads = 1;
#endif
#pragma omp single
        others.resize(std::size_t(threads - 1));
        const int first = static_cast<int>(std::int64_t(n) * thread / threads);
        const int last = static_cast<int>(std::int64_t(n) * (thread + 1) / threads);
        Rows<REAL>& out = thread == 0 ? table : others[std::size_t(thread - 1)];
        if (thread > 0) {
            out.Reserve(std::size_t(last - first),
                        estimate * std::size_t(last - first) / std::size_t(n) + 64);
        }
        Accumulator<VERTEX_REAL> acc(vertexTable);
        // One row ahead: the next row's masks are found and its stencils prefetched
        // before this row's are summed.
        auto prefetch = [&acc](int vertex, const stencils::LimitTangents& t) {
            acc.Prefetch(vertex);
            for (const auto* terms : {&t.du, &t.dv}) {
                for (const auto& term : *terms) {
                    acc.Prefetch(term.first);
                }
            }
        };
        stencils::LimitTangents next;
        if (first < last) {
            next = tangents(rows[std::size_t(first)]);
        }
        for (int i = first; i < last; ++i) {
            const stencils::LimitTangents t = std::exchange(next, stencils::LimitTangents());
            if (i + 1 < last) {
                next = tangents(rows[std::size_t(i) + 1]);
                prefetch(rows[std::size_t(i) + 1], next);
            }
            exact += t.exact ? 1 : 0;
            acc.Add(rows[std::size_t(i)], 0, 1.0);
            for (const auto& term : t.du) {
                acc.Add(term.first, 1, term.second);
            }
            for (const auto& term : t.dv) {
                acc.Add(term.first, 2, term.second);
            }
            const int size = acc.Sort();
            out.sizes.push_back(size);
            const std::size_t at = out.sources.size();
            out.sources.resize(at + std::size_t(size));
            for (auto* v : {&out.w, &out.du, &out.dv}) {
                v->resize(at + std::size_t(size));
            }
            acc.Emit(&out.sources[at], &out.w[at], &out.du[at], &out.dv[at]);
        }
        // The other blocks appended one array per thread: most of it is the first touch
        // of the table's reserved memory.
#pragma omp barrier
#pragma omp sections
        {
#pragma omp section
            AppendBlocks(&Rows<REAL>::sources, table, others);
#pragma omp section
            AppendBlocks(&Rows<REAL>::w, table, others);
#pragma omp section
            AppendBlocks(&Rows<REAL>::du, table, others);
#pragma omp section
            AppendBlocks(&Rows<REAL>::dv, table, others);
#pragma omp section
            AppendBlocks(&Rows<REAL>::sizes, table, others);
        }
    }
    *numExact = exact;
    std::vector<int> offsets(static_cast<std::size_t>(n));
    int running = 0;
    for (int i = 0; i < n; ++i) {
        offsets[std::size_t(i)] = running;
        running += table.sizes[std::size_t(i)];
    }
    return std::make_unique<LimitStencilTableReal<REAL>>(
        vertexTable.GetNumControlVertices(), std::move(table.sizes), std::move(offsets),
        std::move(table.sources), std::move(table.w), std::move(table.du), std::move(table.dv));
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
    const int n =
        rows.empty() ? tangents.GetLevel().GetNumVertices() : static_cast<int>(rows.size());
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
