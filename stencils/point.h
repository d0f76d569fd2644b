#ifndef ISUBD_STENCILS_POINT_H
#define ISUBD_STENCILS_POINT_H

#include <array>

namespace isubd {
namespace stencils {

/// \file
/// \brief The point facade: what every scheme's rules are written against.
///
/// A rule computes each child vertex as a weighted sum of parent vertices through two
/// calls on a point type T, the interface of OpenSubdiv's Far::PrimvarRefiner:
///
///     void T::Clear();                                   // this = 0
///     void T::AddWithWeight(const T& source, REAL w);    // this += w * source
///
/// Run on positions (Point below, or any vertex primvar of the user's) the rules refine a
/// mesh directly; run on SparseStencil (sparseStencil.h) they build stencil tables. Rules
/// are written once, as templates over T, and serve both (docs/architecture.md).

/// \brief A point of DIM coordinates of type REAL with the point facade: positions,
/// colours, any vertex primvar of a fixed width.
template <class REAL, int DIM = 3>
struct Point {
    std::array<REAL, DIM> coords{};

    void Clear() { coords.fill(REAL(0)); }

    void AddWithWeight(const Point& src, REAL weight) {
        for (int i = 0; i < DIM; ++i) {
            coords[i] += weight * src.coords[i];
        }
    }

    REAL& operator[](int i) { return coords[i]; }
    const REAL& operator[](int i) const { return coords[i]; }
};

using Point3d = Point<double, 3>;
using Point3f = Point<float, 3>;

} // namespace stencils
} // namespace isubd

#endif // ISUBD_STENCILS_POINT_H
