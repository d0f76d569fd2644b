#ifndef ISUBD_MASK_LAGRANGE_MASK_H
#define ISUBD_MASK_LAGRANGE_MASK_H

#include "isubd/mask/laurentPolynomial.h"
#include "isubd/mask/rational.h"

#include <string>
#include <utility>
#include <vector>

namespace isubd {
namespace mask {

/// \brief Exact mask of the (2N+4)-point n-ary interpolatory scheme.
///
/// Khan, Batool and Mukhtar (2014), "Construction and Application of Subdivision Surface
/// Scheme Using Lagrange Interpolation Polynomial", (2.1)-(2.11), after Mustafa and Najma
/// (2010); built as docs/math.md section 2 defines it (the paper's printed formulas carry
/// typos, see docs/errata.md).
///
/// The rule for shift s (the new point at parameter i + s/n) has weights w_mu(s) on the
/// coarse points f_{i+mu}, mu = -N-1 .. N+2:
///  - s = 1 .. n-1: the outer weights are the free tension parameters,
///    w_{-N-1}(s) = A_s and w_{N+2}(s) = A_{n-s}; the inner ones correct the (2N+2)-point
///    Lagrange rule so that polynomials of degree <= 2N+1 are still reproduced. The default
///    A_s makes the rule the full (2N+4)-point Lagrange rule (reproduction degree 2N+3).
///  - s = 0: f_{ni} = f_i + v * delta^{2N+2} f_i (v = 0: interpolatory).
/// The mask a_k (with f^{k+1}_{ni+s} = sum_j a_{nj+s} f^k_{i-j}) is a_{s - n mu} = w_mu(s);
/// it is symmetric, a_k = a_{-k}, by construction, for any tensions.
class LagrangeMask {
public:
    /// Largest arity and N accepted (masks stay exact for any size; these bound the work).
    static constexpr int kMaxArity = 64;
    static constexpr int kMaxHalfWidth = 32;

    /// \param arity      n >= 2
    /// \param numPoints  2N+4 for some N >= 0 (4, 6, 8, ...)
    /// \param tensions   empty for the default (Lagrange) tension, else A_1 .. A_{n-1}
    /// \param v          the vertex parameter (0: interpolatory)
    /// Throws std::invalid_argument with a one-line reason when a precondition fails.
    LagrangeMask(int arity, int numPoints, std::vector<Rational> tensions = {}, Rational v = 0);

    /// The default tensions A_s = L_{-N-1}(s/n), the weight of node -N-1 in the Lagrange
    /// basis on the 2N+4 nodes -N-1 .. N+2, for s = 1 .. n-1.
    static std::vector<Rational> GetDefaultTensions(int arity, int halfWidth);

    int GetArity() const { return _arity; }
    /// N, where the scheme has 2N+4 points.
    int GetHalfWidth() const { return _halfWidth; }
    int GetNumPoints() const { return 2 * _halfWidth + 4; }
    /// Offsets of the first and last coarse point of every rule: -N-1 and N+2.
    int GetFirstNode() const { return -_halfWidth - 1; }
    int GetLastNode() const { return _halfWidth + 2; }

    /// A_1 .. A_{n-1} (index s-1).
    const std::vector<Rational>& GetTensions() const { return _tensions; }
    bool HasDefaultTension() const { return _defaultTension; }
    const Rational& GetVertexParameter() const { return _v; }
    bool IsInterpolatory() const { return _v == 0; }

    /// Weights w_mu(shift) on the nodes GetFirstNode() .. GetLastNode().
    const std::vector<Rational>& GetRule(int shift) const { return _rules.at(shift); }
    /// w_node(shift); 0 for a node outside the rule.
    Rational GetWeight(int shift, int node) const;
    /// The rule in floating point, each weight correctly rounded.
    template <class REAL>
    std::vector<REAL> GetRuleAs(int shift) const;

    /// The mask coefficient a_k.
    Rational GetCoefficient(int k) const;
    /// The smallest [lo, hi] outside which a_k = 0.
    std::pair<int, int> GetSupport() const;
    /// The symbol a(z) = sum_k a_k z^k (a(1) = n for a convergent scheme).
    LaurentPolynomial GetSymbol() const;

    /// True when every shift's weights sum to exactly 1 (the paper's (2.2)).
    bool SatisfiesSumRule() const;
    /// True when a_k = a_{-k} for every k.
    bool IsSymmetric() const;

    /// The degree d such that every polynomial of degree <= d is reproduced exactly and
    /// x^(d+1) is not, found by applying the rules to exact samples.
    int GetReproductionDegree() const;

    /// "lagrange-<n>ary-<2N+4>pt", the name benchmarks and files use.
    std::string GetName() const;

private:
    int _arity;
    int _halfWidth;
    bool _defaultTension;
    std::vector<Rational> _tensions;
    Rational _v;
    std::vector<std::vector<Rational>> _rules; // [shift][node - first]
};

/// The mask coefficient a_k from the closed form of docs/math.md section 2 (the paper's
/// (2.5)/(3.4) with its errata corrected); an independent derivation of
/// LagrangeMask::GetCoefficient. tensions empty means the default closed form
/// a_{n(N+1)+s} = -prod_{m=-N-2}^{N}(s + n m) / (n^{2N+3} (2N+3)!).
Rational ClosedFormCoefficient(int arity, int halfWidth, int k,
                               const std::vector<Rational>& tensions = {}, const Rational& v = 0);

/// Resolves user tensions given per shift s = 1 .. n-1, each either as A_s alone or as the
/// pair (A_s, B_s) of the rule's two outer weights. The mask is symmetric only when
/// B_s = A_{n-s}; a pair that breaks this throws std::invalid_argument naming the shift.
/// Returns A_1 .. A_{n-1}.
std::vector<Rational> ResolveTensions(int arity,
                                      const std::vector<std::vector<Rational>>& perShift);

} // namespace mask
} // namespace isubd

#endif // ISUBD_MASK_LAGRANGE_MASK_H
