#ifndef ISUBD_STENCILS_LAGRANGE_CURVE_H
#define ISUBD_STENCILS_LAGRANGE_CURVE_H

#include "isubd/mask/lagrangeMask.h"
#include "isubd/stencils/endMode.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace isubd {
namespace stencils {

/// The auxiliary points f_{-m}, m = 1 .. N+1, beyond the start of an open polygon, as
/// exact weights on its first points f_0, f_1, ... (result[m-1][k] weighs f_k).
std::vector<std::vector<mask::Rational>> GetAuxiliaryWeights(int halfWidth, EndMode mode);

/// \brief The (2N+4)-point n-ary curve scheme on closed and open polygons.
///
/// Rules are written once against the point facade (T::Clear, T::AddWithWeight(const T&,
/// REAL)): T = Point refines positions, T = SparseStencil builds
/// stencils. REAL is float, double or mask::Rational (exact).
template <class REAL>
class LagrangeCurve {
public:
    explicit LagrangeCurve(const mask::LagrangeMask& mask, EndMode ends = EndMode::Paper);

    int GetArity() const { return _arity; }
    EndMode GetEndMode() const { return _ends; }

    /// The fewest points a polygon may have: 3 closed; N+2 (paper) or 2N+2 (polynomial),
    /// and at least 2, open.
    int GetMinNumPoints(bool closed) const;
    /// Throws std::invalid_argument with the reason when numPoints is too small.
    void CheckNumPoints(int numPoints, bool closed) const;
    /// n M closed, n (M-1) + 1 open.
    int GetNumRefinedPoints(int numPoints, bool closed) const {
        return closed ? _arity * numPoints : _arity * (numPoints - 1) + 1;
    }

    /// Offset of each rule's first coarse point (-N-1).
    int GetFirstNode() const { return _first; }
    /// The rule of a shift: weights on the coarse points GetFirstNode() + j.
    const std::vector<REAL>& GetRule(int shift) const { return _rules[shift]; }
    /// The auxiliary point m (1-based) beyond an end, as weights on the points f_0, f_1, ...
    /// counted from that end.
    const std::vector<REAL>& GetAuxiliary(int m) const { return _aux[m - 1]; }
    /// How many auxiliary points the rules reach (N+1).
    int GetNumAuxiliary() const { return static_cast<int>(_aux.size()); }
    /// How many points beyond an end each auxiliary point may use.
    int GetNumAuxiliarySources() const {
        return _aux.empty() ? 0 : static_cast<int>(_aux.front().size());
    }

    /// One level: dst[n i + s] is the new point at parameter i + s/n.
    /// dst must hold GetNumRefinedPoints(numPoints, closed) elements.
    template <class T>
    void Refine(const T* src, int numPoints, bool closed, T* dst) const;

private:
    template <class T>
    void AddNode(const T* src, int numPoints, bool closed, int index, REAL weight, T& dst) const;

    int _arity;
    int _first; // -N-1
    EndMode _ends;
    std::vector<std::vector<REAL>> _rules; // [shift][node - first]
    std::vector<std::vector<REAL>> _aux;   // [m - 1][k]
};

/// \brief The average number of entries of the factorized stencils after `level` levels
/// of a curve scheme on a closed polygon, composed as stencil tables are (for memory
/// estimates). Levels are refined only as far as asked, and kept: asking for levels 1, 2,
/// ... costs one pass. Sizes settle after a few levels, so deep levels reuse the deepest one
/// that stays small. Thread-safe.
class StencilSizeSeries {
public:
    explicit StencilSizeSeries(const LagrangeCurve<double>& curve);
    ~StencilSizeSeries();
    StencilSizeSeries(const StencilSizeSeries&) = delete;
    StencilSizeSeries& operator=(const StencilSizeSeries&) = delete;

    double Get(int level);

private:
    struct State;
    std::unique_ptr<State> _state;
};

/// Exact weights to REAL, each correctly rounded (kept exact for REAL = mask::Rational).
template <class REAL>
std::vector<REAL> ConvertWeights(const std::vector<mask::Rational>& weights);
template <>
std::vector<mask::Rational>
ConvertWeights<mask::Rational>(const std::vector<mask::Rational>& weights);

template <class REAL>
LagrangeCurve<REAL>::LagrangeCurve(const mask::LagrangeMask& mask, EndMode ends)
    : _arity(mask.GetArity())
    , _first(mask.GetFirstNode())
    , _ends(ends) {
    for (int s = 0; s < _arity; ++s) {
        _rules.push_back(ConvertWeights<REAL>(mask.GetRule(s)));
    }
    for (const std::vector<mask::Rational>& aux : GetAuxiliaryWeights(mask.GetHalfWidth(), ends)) {
        _aux.push_back(ConvertWeights<REAL>(aux));
    }
}

template <class REAL>
int LagrangeCurve<REAL>::GetMinNumPoints(bool closed) const {
    if (closed) {
        return 3;
    }
    int needed = static_cast<int>(_aux.empty() ? 0 : _aux.front().size());
    return needed < 2 ? 2 : needed;
}

template <class REAL>
void LagrangeCurve<REAL>::CheckNumPoints(int numPoints, bool closed) const {
    int needed = GetMinNumPoints(closed);
    if (numPoints < needed) {
        throw std::invalid_argument(std::string(closed ? "a closed" : "an open") + " polygon has " +
                                    std::to_string(numPoints) +
                                    " points, but this scheme needs at least " +
                                    std::to_string(needed) +
                                    (closed ? ""
                                            : std::string(" to supply its auxiliary points in '") +
                                                  GetEndModeName(_ends) + "' end mode"));
    }
}

template <class REAL>
template <class T>
void LagrangeCurve<REAL>::AddNode(const T* src, int numPoints, bool closed, int index, REAL weight,
                                  T& dst) const {
    if (closed) {
        int i = index % numPoints;
        dst.AddWithWeight(src[i < 0 ? i + numPoints : i], weight);
    } else if (index < 0) {
        // Auxiliary point before the start: weights on f_0, f_1, ...
        const std::vector<REAL>& aux = _aux[-index - 1];
        for (std::size_t k = 0; k < aux.size(); ++k) {
            if (aux[k] != REAL(0)) {
                dst.AddWithWeight(src[k], weight * aux[k]);
            }
        }
    } else if (index >= numPoints) {
        // Mirror image beyond the end: weights on f_{M-1}, f_{M-2}, ...
        const std::vector<REAL>& aux = _aux[index - numPoints];
        for (std::size_t k = 0; k < aux.size(); ++k) {
            if (aux[k] != REAL(0)) {
                dst.AddWithWeight(src[numPoints - 1 - static_cast<int>(k)], weight * aux[k]);
            }
        }
    } else {
        dst.AddWithWeight(src[index], weight);
    }
}

template <class REAL>
template <class T>
void LagrangeCurve<REAL>::Refine(const T* src, int numPoints, bool closed, T* dst) const {
    CheckNumPoints(numPoints, closed);
    const int numSegments = closed ? numPoints : numPoints - 1;
    for (int i = 0; i <= numSegments; ++i) {
        // The last coarse point of an open polygon only has its vertex rule.
        const int numShifts = (i == numSegments) ? (closed ? 0 : 1) : _arity;
        for (int s = 0; s < numShifts; ++s) {
            T& out = dst[_arity * i + s];
            out.Clear();
            const std::vector<REAL>& rule = _rules[s];
            for (std::size_t j = 0; j < rule.size(); ++j) {
                if (rule[j] != REAL(0)) {
                    AddNode(src, numPoints, closed, i + _first + static_cast<int>(j), rule[j], out);
                }
            }
        }
    }
}

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_LAGRANGE_CURVE_H
