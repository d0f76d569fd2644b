#include "isubd/stencils/refineLevel.h"

#include "isubd/stencils/terms.h"

#include <exception>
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

template <class T>
void Drive(const Scheme& scheme, const topology::QuadRefinement& refinement, const T* src, T* dst) {
    const std::unique_ptr<LevelMasks> masks = scheme.CreateLevelMasks(refinement);
    const std::vector<MaskPhase>& phases = masks->GetPhases();
    const Applier<T> applier(masks->RepeatsPoints());
    const int numChildren = refinement.GetNumChildVertices();
    // A blended child of a phase that reads parents keeps both evaluations, for the
    // children of later phases that read it in their own evaluation.
    std::vector<T> smoothValues, sharpValues;
    std::vector<char> kept;
    auto fromSrc = [&](int i) -> const T& { return src[i]; };
    auto fromDst = [&](int i) -> const T& { return dst[i]; };
    std::exception_ptr error;
    for (std::size_t p = 0; p < phases.size(); ++p) {
        const MaskPhase& phase = phases[p];
        const int phaseIndex = static_cast<int>(p);
        bool blends = false;
        for (int g = 0; g < phase.numGroups && !blends; ++g) {
            blends = masks->GetBlend(phaseIndex, g) > 0.0f;
        }
        if (blends && !phase.readsChildren && kept.empty()) {
            smoothValues.resize(std::size_t(numChildren));
            sharpValues.resize(std::size_t(numChildren));
            kept.assign(std::size_t(numChildren), 0);
        }
#pragma omp parallel
        {
            const std::unique_ptr<MaskScratch> scratch = masks->CreateScratch();
            MaskRows rows, sharpRows;
            Terms terms, other;
#pragma omp for schedule(dynamic, 256)
            for (int g = 0; g < phase.numGroups; ++g) {
                try {
                    const double s = blends ? masks->GetBlend(phaseIndex, g) : 0.0f;
                    rows.Clear();
                    if (s == 0.0) {
                        masks->Compute(MaskEvaluation::Smooth, phaseIndex, g, 1.0, scratch.get(),
                                       rows);
                        for (int r = 0; r < rows.GetNumRows(); ++r) {
                            T& out = dst[rows.GetChild(r)];
                            out.Clear();
                            applier.Take(rows, r, terms);
                            if (phase.readsChildren) {
                                applier.Accumulate(terms, fromDst, out);
                            } else {
                                applier.Accumulate(terms, fromSrc, out);
                            }
                        }
                        continue;
                    }
                    sharpRows.Clear();
                    if (!phase.readsChildren) {
                        // Both evaluations, kept, then (1 - s) smooth + s sharp.
                        masks->Compute(MaskEvaluation::Smooth, phaseIndex, g, 1.0, scratch.get(),
                                       rows);
                        masks->Compute(MaskEvaluation::Sharp, phaseIndex, g, 1.0, scratch.get(),
                                       sharpRows);
                        for (int r = 0; r < rows.GetNumRows(); ++r) {
                            const int c = rows.GetChild(r);
                            terms.clear();
                            for (const MaskRows* evaluation : {&rows, &sharpRows}) {
                                applier.Take(*evaluation, r, other);
                                const bool smooth = evaluation == &rows;
                                T& value = smooth ? smoothValues[std::size_t(c)]
                                                  : sharpValues[std::size_t(c)];
                                value.Clear();
                                applier.Accumulate(other, fromSrc, value);
                                const double part = smooth ? 1 - s : s;
                                for (const auto& t : other) {
                                    terms.emplace_back(t.first, t.second * part);
                                }
                            }
                            kept[std::size_t(c)] = 1;
                            applier.Prepare(terms);
                            dst[c].Clear();
                            applier.Accumulate(terms, fromSrc, dst[c]);
                        }
                        continue;
                    }
                    // Each evaluation from the children of the same evaluation.
                    masks->Compute(MaskEvaluation::Smooth, phaseIndex, g, 1 - s, scratch.get(),
                                   rows);
                    masks->Compute(MaskEvaluation::Sharp, phaseIndex, g, s, scratch.get(),
                                   sharpRows);
                    for (int r = 0; r < rows.GetNumRows(); ++r) {
                        T& out = dst[rows.GetChild(r)];
                        out.Clear();
                        for (const MaskRows* evaluation : {&rows, &sharpRows}) {
                            const std::vector<T>& values =
                                evaluation == &rows ? smoothValues : sharpValues;
                            applier.Take(*evaluation, r, terms);
                            applier.Accumulate(
                                terms,
                                [&](int i) -> const T& {
                                    return !kept.empty() && kept[std::size_t(i)]
                                               ? values[std::size_t(i)]
                                               : dst[i];
                                },
                                out);
                        }
                    }
                } catch (...) {
#pragma omp critical
                    if (!error) {
                        error = std::current_exception();
                    }
                }
            }
        }
        if (error) {
            std::rethrow_exception(error);
        }
    }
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
