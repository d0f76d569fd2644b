#ifndef ISUBD_FAR_PRIMVAR_REFINER_H
#define ISUBD_FAR_PRIMVAR_REFINER_H

#include "isubd/far/refiner.h"
#include "isubd/stencils/point.h"
#include "isubd/topology/compressedRows.h"

#include <memory>
#include <mutex>
#include <type_traits>
#include <vector>

namespace isubd {
namespace stencils {
template <class Real>
class SparseStencil;
}
namespace far {

/// \brief Refines vertex data level by level with a Refiner's scheme: the role of
/// Far::PrimvarRefiner.
///
/// Interpolate<T> works for any T with the point facade (stencils/point.h): T::Clear() and
/// T::AddWithWeight(const T&, weight), e.g. positions, colours or any vertex primvar of
/// any width. For stencils::Point3d and stencils::SparseStencil<double> the scheme's rules
/// run on the data directly; for any other T they run once per level on sparse stencils
/// (the same rules), and those stencils are applied to T, so that results are the same.
/// Thread-safe: concurrent Interpolate calls on one PrimvarRefiner are allowed.
class PrimvarRefiner {
public:
    /// The refiner must outlive this object.
    explicit PrimvarRefiner(const Refiner& refiner);

    const Refiner& GetRefiner() const { return _refiner; }

    /// One level: dst holds the vertices of `level`, src those of level - 1.
    /// \pre 1 <= level <= GetRefiner().GetMaxLevel().
    template <class T>
    void Interpolate(int level, const T* src, T* dst) const;

    /// Level-0 vertex data from control vertex data: a copy unless the input was split
    /// into quads (non-quad input), then the split's weights (Refiner::GetControlMap()).
    template <class T>
    void InterpolateControl(const T* control, T* level0) const;

    /// A level's stencils over the vertices of the level before it, row c for child c
    /// (built on first use and kept).
    const topology::CompressedRows& GetLevelStencils(int level) const;

private:
    // The scheme's masks applied to the data itself (the driver, stencils/refineLevel.h).
    void InterpolateDirect(int level, const stencils::Point3d* src, stencils::Point3d* dst) const;
    void InterpolateDirect(int level, const stencils::SparseStencil<double>* src,
                           stencils::SparseStencil<double>* dst) const;

    const Refiner& _refiner;
    mutable std::mutex _mutex;
    mutable std::vector<std::unique_ptr<topology::CompressedRows>> _levels;
};

template <class T>
void PrimvarRefiner::Interpolate(int level, const T* src, T* dst) const {
    if constexpr (std::is_same<T, stencils::Point3d>::value ||
                  std::is_same<T, stencils::SparseStencil<double>>::value) {
        InterpolateDirect(level, src, dst);
    } else {
        const topology::CompressedRows& s = GetLevelStencils(level);
        const int numChildren = s.GetNumRows();
        for (int c = 0; c < numChildren; ++c) {
            dst[c].Clear();
            for (int k = s.offsets[c]; k < s.offsets[c + 1]; ++k) {
                dst[c].AddWithWeight(src[s.indices[k]], s.weights[k]);
            }
        }
    }
}

template <class T>
void PrimvarRefiner::InterpolateControl(const T* control, T* level0) const {
    const ControlMap& map = _refiner.GetControlMap();
    const int n = _refiner.GetLevel(0).GetNumVertices();
    for (int v = 0; v < n; ++v) {
        level0[v].Clear();
        if (map.IsIdentity()) {
            level0[v].AddWithWeight(control[v], 1.0);
            continue;
        }
        for (int k = map.rows.offsets[v]; k < map.rows.offsets[v + 1]; ++k) {
            level0[v].AddWithWeight(control[map.rows.indices[k]], map.rows.weights[k]);
        }
    }
}

} // namespace far
} // namespace isubd

#endif // ISUBD_FAR_PRIMVAR_REFINER_H
