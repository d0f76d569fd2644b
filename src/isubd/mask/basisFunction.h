#ifndef ISUBD_MASK_BASIS_FUNCTION_H
#define ISUBD_MASK_BASIS_FUNCTION_H

#include "isubd/mask/lagrangeMask.h"

#include <vector>

namespace isubd {
namespace mask {

/// \brief The basis function phi of an interpolatory n-ary curve scheme (the limit of the
/// delta sequence) and its derivative, at any real x (docs/limit.md, "Any (face, u, v)").
///
/// phi is tabulated at x = k / n^depth by refining the delta sequence `depth` times, so
/// those values are the scheme's own refined points; phi' there is the scheme's exact
/// derivative mask applied to the same level (GetDerivativeMaskOrDifference). Between
/// nodes phi is the cubic Hermite interpolant of those values and derivatives, whose
/// error is O(h^(1 + alpha)) for h = n^-depth and alpha the Hoelder exponent of phi'.
/// At the nodes, and so at every grid parameter k / n^L with L <= depth, the values are
/// the refined points themselves.
class BasisFunction {
public:
    /// \param depth how often the delta sequence is refined; the table holds
    ///        2 * radius * n^depth + 1 nodes per array.
    /// \pre the mask is interpolatory.
    /// \throw std::invalid_argument otherwise.
    BasisFunction(const LagrangeMask& mask, int depth);

    int GetArity() const { return _arity; }
    int GetDepth() const { return _depth; }
    /// phi is 0 outside (-radius, radius).
    int GetRadius() const { return _radius; }
    /// phi(x) and phi'(x) (0 outside the support).
    void Evaluate(double x, double* value, double* derivative) const;
    /// phi(x - i) and phi'(x - i) for i = first .. first + count - 1, into values[i - first]
    /// and derivatives[i - first]: the same as Evaluate, the Hermite weights found once.
    void EvaluateShifts(double x, int first, int count, double* values, double* derivatives) const;

private:
    int _arity, _depth, _radius;
    double _scale;      // n^depth: nodes per unit
    long long _numHalf; // radius * n^depth
    std::vector<double> _values, _derivatives;
};

/// The largest depth at which a table of arity n holds at most `maxNodesPerUnit` nodes
/// per unit interval (at least 1).
int GetBasisDepth(int arity, long long maxNodesPerUnit);

} // namespace mask
} // namespace isubd

#endif // ISUBD_MASK_BASIS_FUNCTION_H
