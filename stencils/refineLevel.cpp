#include "isubd/stencils/refineLevel.h"

#include "isubd/stencils/levelMasks.h"
#include "isubd/stencils/terms.h"
#include "isubd/topology/parallel.h"
#include "isubd/topology/quadRefinement.h"

#include <type_traits>
#include <vector>

namespace isubd {
namespace stencils {

namespace {

using internal::Terms;

// What the driver does to one mask before applying it: stencils keep one entry per vertex
// and no zeros, so repeated points are merged; points take them as they come, a few more
// additions being cheaper than the sort.
template <class T>
class Applier {
public:
    explicit Applier(bool repeatsPoints)
        : _merge(repeatsPoints && !std::is_same<T, Point3d>::value) {}

    // Row `row` of `rows`, scaled by `scale` unless it is 1, into `terms` (replacing them).
    void Take(const MaskRows& rows, int row, Terms& terms) const {
        const Terms& all = rows.GetAllTerms();
        terms.assign(all.begin() + static_cast<std::ptrdiff_t>(rows.GetBegin(row)),
                     all.begin() + static_cast<std::ptrdiff_t>(rows.GetEnd(row)));
        Prepare(terms);
    }
    // out += row `row` of `rows` applied to `point`: straight from the rows where nothing
    // is merged (positions: the copy into `terms` cost a quarter of the rules' time).
    template <class Lookup>
    void Apply(const MaskRows& rows, int row, Terms& terms, const Lookup& point, T& out) const {
        if (!_merge) {
            const Terms& all = rows.GetAllTerms();
            for (std::size_t k = rows.GetBegin(row), end = rows.GetEnd(row); k < end; ++k) {
                out.AddWithWeight(point(all[k].first), all[k].second);
            }
            return;
        }
        Take(rows, row, terms);
        Accumulate(terms, point, out);
    }
    void Prepare(Terms& terms) const {
        if (_merge) {
            internal::Merge(terms);
        }
    }
    // out += sum of weight * point(index).
    template <class Lookup>
    static void Accumulate(const Terms& terms, const Lookup& point, T& out) {
        for (const auto& t : terms) {
            out.AddWithWeight(point(t.first), t.second);
        }
    }

private:
    bool _merge;
};

// One refinement step of one scheme's masks on points of type T.
template <class T>
class Driver {
public:
    Driver(const LevelMasks& masks, int numChildren, const T* src, T* dst)
        : _masks(masks)
        , _applier(masks.RepeatsPoints())
        , _numChildren(numChildren)
        , _src(src)
        , _dst(dst) {}

    void Run() {
        const std::vector<MaskPhase>& phases = _masks.GetPhases();
        for (std::size_t p = 0; p < phases.size(); ++p) {
            RunPhase(static_cast<int>(p), phases[p]);
        }
    }

private:
    // The groups of one phase in parallel; the first exception is rethrown after them.
    void RunPhase(int phase, const MaskPhase& info) {
        const bool parallel = info.numGroups >= topology::kMinParallelItems;
        if (info.keepsParents) {
#pragma omp parallel for schedule(static) if (parallel)
            for (int v = 0; v < info.numGroups; ++v) {
                _dst[v].Clear();
                _dst[v].AddWithWeight(_src[v], 1.0); // what the mask {(v, 1)} gave
            }
            return;
        }
        bool blends = false;
        for (int g = 0; g < info.numGroups && !blends; ++g) {
            blends = _masks.GetBlend(phase, g) > 0.0f;
        }
        if (blends && !info.readsChildren && _kept.empty()) {
            _smoothValues.resize(std::size_t(_numChildren));
            _sharpValues.resize(std::size_t(_numChildren));
            _kept.assign(std::size_t(_numChildren), 0);
        }
        topology::FirstException error;
#pragma omp parallel if (parallel)
        {
            Scratch scratch{_masks.CreateScratch(), {}, {}, {}, {}};
#pragma omp for schedule(dynamic, 256)
            for (int g = 0; g < info.numGroups; ++g) {
                try {
                    const double s = blends ? _masks.GetBlend(phase, g) : 0.0f;
                    if (s == 0.0) {
                        Evaluate(phase, g, info.readsChildren, scratch);
                    } else if (!info.readsChildren) {
                        EvaluateAndKeep(phase, g, s, scratch);
                    } else {
                        EvaluateFromKept(phase, g, s, scratch);
                    }
                } catch (...) {
                    error.Keep();
                }
            }
        }
        error.Rethrow();
    }

    struct Scratch {
        std::unique_ptr<MaskScratch> masks;
        MaskRows rows, sharpRows;
        Terms terms, other;
    };

    // The smooth evaluation alone.
    void Evaluate(int phase, int g, bool readsChildren, Scratch& w) {
        w.rows.Clear();
        _masks.Compute(MaskEvaluation::Smooth, phase, g, 1.0, w.masks.get(), w.rows);
        for (int r = 0; r < w.rows.GetNumRows(); ++r) {
            T& out = _dst[w.rows.GetChild(r)];
            out.Clear();
            if (readsChildren) {
                _applier.Apply(
                    w.rows, r, w.terms, [&](int i) -> const T& { return _dst[i]; }, out);
            } else {
                _applier.Apply(
                    w.rows, r, w.terms, [&](int i) -> const T& { return _src[i]; }, out);
            }
        }
    }

    // Both evaluations from the parents, kept, then (1 - s) smooth + s sharp.
    void EvaluateAndKeep(int phase, int g, double s, Scratch& w) {
        w.rows.Clear();
        w.sharpRows.Clear();
        _masks.Compute(MaskEvaluation::Smooth, phase, g, 1.0, w.masks.get(), w.rows);
        _masks.Compute(MaskEvaluation::Sharp, phase, g, 1.0, w.masks.get(), w.sharpRows);
        auto fromSrc = [&](int i) -> const T& { return _src[i]; };
        for (int r = 0; r < w.rows.GetNumRows(); ++r) {
            const int c = w.rows.GetChild(r);
            w.terms.clear();
            for (const MaskRows* evaluation : {&w.rows, &w.sharpRows}) {
                _applier.Take(*evaluation, r, w.other);
                const bool smooth = evaluation == &w.rows;
                T& value = smooth ? _smoothValues[std::size_t(c)] : _sharpValues[std::size_t(c)];
                value.Clear();
                _applier.Accumulate(w.other, fromSrc, value);
                const double part = smooth ? 1 - s : s;
                for (const auto& t : w.other) {
                    w.terms.emplace_back(t.first, t.second * part);
                }
            }
            _kept[std::size_t(c)] = 1;
            _applier.Prepare(w.terms);
            _dst[c].Clear();
            _applier.Accumulate(w.terms, fromSrc, _dst[c]);
        }
    }

    // Each evaluation, weighted 1 - s and s, from the children of the same evaluation.
    void EvaluateFromKept(int phase, int g, double s, Scratch& w) {
        w.rows.Clear();
        w.sharpRows.Clear();
        _masks.Compute(MaskEvaluation::Smooth, phase, g, 1 - s, w.masks.get(), w.rows);
        _masks.Compute(MaskEvaluation::Sharp, phase, g, s, w.masks.get(), w.sharpRows);
        for (int r = 0; r < w.rows.GetNumRows(); ++r) {
            T& out = _dst[w.rows.GetChild(r)];
            out.Clear();
            for (const MaskRows* evaluation : {&w.rows, &w.sharpRows}) {
                const std::vector<T>& values = evaluation == &w.rows ? _smoothValues : _sharpValues;
                _applier.Apply(
                    *evaluation, r, w.terms,
                    [&](int i) -> const T& {
                        return !_kept.empty() && _kept[std::size_t(i)] ? values[std::size_t(i)]
                                                                       : _dst[i];
                    },
                    out);
            }
        }
    }

    const LevelMasks& _masks;
    const Applier<T> _applier;
    const int _numChildren;
    const T* _src;
    T* _dst;
    std::vector<T> _smoothValues, _sharpValues; // of the children kept, by child
    std::vector<char> _kept;
};

template <class T>
void Drive(const Scheme& scheme, const topology::QuadRefinement& refinement, const T* src, T* dst) {
    const std::unique_ptr<LevelMasks> masks = scheme.CreateLevelMasks(refinement);
    Driver<T>(*masks, refinement.GetNumChildVertices(), src, dst).Run();
}

} // namespace

void RefineLevel(const Scheme& scheme, const topology::QuadRefinement& refinement,
                 const Point3d* src, Point3d* dst) {
    Drive(scheme, refinement, src, dst);
}

void RefineLevel(const Scheme& scheme, const topology::QuadRefinement& refinement,
                 const SparseStencil<double>* src, SparseStencil<double>* dst) {
    Drive(scheme, refinement, src, dst);
}

} // namespace stencils
} // namespace isubd
