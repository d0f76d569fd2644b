#ifndef ISUBD_MASK_DERIVATIVE_MASK_H
#define ISUBD_MASK_DERIVATIVE_MASK_H

#include "isubd/mask/laurentPolynomial.h"
#include "isubd/mask/rational.h"

#include <vector>

namespace isubd {
namespace mask {

/// \brief The exact limit derivative at a vertex of an interpolatory n-ary curve scheme,
/// as weights on the vertices of its level (docs/limit.md).
///
/// For a stationary scheme with mask a and basis function phi (phi(x) = sum_j a_j
/// phi(n x - j)), the derivative of the limit curve at vertex 0 is sum_m f_m phi'(-m),
/// in units of the level's vertex spacing. The values d_k = phi'(k) are the left
/// eigenvector of the local subdivision matrix for the eigenvalue 1/n,
/// d_k = n sum_j a_j d_{nk - j}, normalised by reproducing the derivative of linear data
/// (sum_m m phi'(-m) = 1); this solves that system exactly (GMP). For the binary 4-point
/// scheme with w = 1/16 it gives (1, -8, 0, 8, -1)/12.
struct DerivativeMask {
    int halfWidth = 0;             ///< weights on f_{-halfWidth} .. f_{halfWidth}
    std::vector<Rational> weights; ///< 2 * halfWidth + 1 of them

    /// The weights in double, each correctly rounded.
    std::vector<double> ToDouble() const;
};

/// \throw std::invalid_argument if the system has no unique solution (e.g. a scheme that
/// does not reproduce linear functions, or whose eigenvalue 1/n is not simple).
DerivativeMask GetDerivativeMask(const LaurentPolynomial& symbol, int arity);

/// The same, or the central difference (-1/2, 0, 1/2) where the limit curve has no
/// derivative mask (e.g. the 4-point scheme at w = 0, which is linear interpolation): the
/// tangents the limit tables then give are the polygon's.
DerivativeMask GetDerivativeMaskOrDifference(const LaurentPolynomial& symbol, int arity);

} // namespace mask
} // namespace isubd

#endif // ISUBD_MASK_DERIVATIVE_MASK_H
