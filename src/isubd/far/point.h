#ifndef ISUBD_FAR_POINT_H
#define ISUBD_FAR_POINT_H

#include <array>

namespace isubd {
namespace far {

/// \brief A position with the point facade (Clear, AddWithWeight) of Far::PrimvarRefiner.
/// Scheme rules refine meshes directly when run on these.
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

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_POINT_H
