#ifndef ISUBD_STENCILS_END_MODE_H
#define ISUBD_STENCILS_END_MODE_H

namespace isubd {
namespace stencils {

/// How an open polygon (or an open side of a grid) supplies the N+1 points its rules need
/// beyond each end.
enum class EndMode {
    /// The seed paper's (2.12): f_{-m} = 2 f_0 - f_m. Reproduces linear functions up to the
    /// ends. Needs N+2 points.
    Paper,
    /// Polynomial extrapolation of degree 2N+1 through the first 2N+2 points of the
    /// current level, redone at every level. Reproduces degree 2N+1 up to the ends.
    /// Needs 2N+2 points. Equals Paper for N = 0.
    Polynomial,
};

/// "paper" or "polynomial".
const char* GetEndModeName(EndMode mode);

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_END_MODE_H
